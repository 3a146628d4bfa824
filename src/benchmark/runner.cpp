#include <fhdrl/benchmark/run_settings.hpp>
#include <fhdrl/benchmark/runner.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/exploration/controller_factory.hpp>
#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/exploration/trial_report.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/atomic_folder.hpp>
#include <fhdrl/io/map_io.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void copy_outcome(const TrialResult& result, TrialRow& row) {
  row.completed = result.completed;
  row.end_reason = to_string(result.end_reason);
  row.time_s = result.time_s;
  row.distance_m = result.distance_m;
  row.exploration_rate = result.exploration_rate;
  row.collisions = result.collisions;
  row.dynamic_collisions = 0;
  for (const CollisionEvent& e : result.collision_events) row.dynamic_collisions += e.dynamic;
  row.goals = result.goals;
  row.blacklisted = result.blacklisted;
  row.recoveries = result.recoveries;
}

// Metrics of a half-run trial mean nothing: keep only the key and the message.
void mark_failed(const std::string& message, TrialRow& row) {
  row.completed = false;
  row.end_reason.clear();
  row.time_s = row.distance_m = row.exploration_rate = 0.0;
  row.collisions = row.dynamic_collisions = row.goals = row.blacklisted = row.recoveries = 0;
  row.failed = true;
  row.error = message;
}

// summary.json and timeline.csv (write_trial_report), and trajectory.csv (x_m,y_m), written as a
// set: the trial's folder appears with all three or not at all.
void write_trial_files(const std::string& dir, const TrialResult& result, const TrialInfo& info) {
  AtomicFolder folder(dir);
  write_trial_report(folder.path(), result, info);
  std::string traj = "x_m,y_m\n";
  for (const Vec2& p : result.trajectory) traj += format_fixed(p.x(), 3) + "," + format_fixed(p.y(), 3) + "\n";
  write_file_atomically(folder.file("trajectory.csv"), traj);
  folder.commit();
}

// The rows already recorded; with `retry_failed` the failed ones are first dropped from the file.
std::vector<TrialRow> recorded_rows(const std::string& csv_path, bool retry_failed) {
  std::vector<TrialRow> rows = read_trials_csv(csv_path);
  const auto failed = [](const TrialRow& r) { return r.failed; };
  if (retry_failed && std::any_of(rows.begin(), rows.end(), failed)) {
    rows.erase(std::remove_if(rows.begin(), rows.end(), failed), rows.end());
    write_trials_csv(csv_path, rows);
  }
  return rows;
}

// Runs its jobs on worker threads, committing each row to the writer as its trial ends and
// reporting progress under one lock. A failed commit stops the pool and is rethrown by run().
class TrialPool {
 public:
  TrialPool(std::vector<const TrialJob*> todo, const BenchmarkProgress& progress, const ExplorationConfig& config,
            const BenchmarkOptions& options, TrialsCsvWriter& writer)
      : todo_(std::move(todo)), progress_(progress), config_(config), options_(options), writer_(writer) {}

  void run() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      report();
    }
    const int threads = std::max(1, std::min<int>(options_.jobs, static_cast<int>(todo_.size())));
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back([this] { work(); });
    work();
    for (std::thread& t : pool) t.join();
    if (write_error_) std::rethrow_exception(write_error_);
  }

 private:
  void work() {
    for (std::size_t i; (i = next_.fetch_add(1)) < todo_.size();) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (write_error_) return;
        ++progress_.running;
        report();
      }
      const TrialRow row = run_trial_job(*todo_[i], config_, options_.out_dir, options_.td3_weights);
      std::lock_guard<std::mutex> lock(mutex_);
      --progress_.running;
      try {
        writer_.append(row);
      } catch (...) {
        write_error_ = std::current_exception();
        return;
      }
      ++progress_.done;
      ++finished_now_;
      if (row.failed) ++progress_.failed;
      report();
    }
  }

  // Called with mutex_ held.
  void report() {
    progress_.elapsed_s = seconds_since(start_);
    const int left = progress_.total - progress_.done;
    progress_.eta_s = finished_now_ > 0 ? progress_.elapsed_s / finished_now_ * left : -1.0;
    if (options_.on_progress) options_.on_progress(progress_);
  }

  const std::vector<const TrialJob*> todo_;
  BenchmarkProgress progress_;
  const ExplorationConfig& config_;
  const BenchmarkOptions& options_;
  TrialsCsvWriter& writer_;
  std::mutex mutex_;
  std::atomic<std::size_t> next_{0};
  int finished_now_ = 0;
  std::exception_ptr write_error_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

void BenchmarkOptions::validate() const {
  if (out_dir.empty()) throw ParameterError("--out", "must name a directory");
  require(jobs >= 1, "--jobs", ">= 1", jobs);
}

TrialRow run_trial_job(const TrialJob& job, const ExplorationConfig& base, const std::string& out_dir,
                       const std::string& td3_weights) {
  const char* controller = to_string(job.method.controller);
  TrialRow row;
  row.map = job.map;
  row.method = job.method.name;
  row.seed = job.seed;
  row.map_path = job.map_path;
  row.selector = job.method.selector;
  row.controller = controller;
  const auto wall_start = std::chrono::steady_clock::now();
  try {
    ExplorationConfig config = base;
    config.selector = job.method.selector;
    if (job.method.heuristic) config.heuristic = *job.method.heuristic;
    config.validate();
    const LoadedMap map = load_map(job.map_path);
    const Pose2 start = default_start_pose(map.grid, config, job.seed);
    const bool td3 = job.method.controller == ControllerKind::Td3;
    ExplorationTrial trial(map.grid, config, start, job.seed,
                           make_controller(job.method.controller, config, td3 ? td3_weights : std::string()));
    const TrialResult& result = trial.run();
    row.wall_s = seconds_since(wall_start);
    copy_outcome(result, row);
    write_trial_files(trial_dir(out_dir, job.map, job.method.name, job.seed), result,
                      TrialInfo{job.map_path, job.method.selector, controller, job.seed, start, row.wall_s});
  } catch (const std::exception& e) {
    mark_failed(e.what(), row);
    row.wall_s = seconds_since(wall_start);
  }
  return row;
}

namespace {

// An exclusive advisory lock on DIR/.lock for the run: two fhdrl_bench processes appending to the
// same trials.csv would each run the missing trials and record them twice. Released when the
// process ends, however it ends (the kernel drops flock locks with the descriptor).
class RunLock {
 public:
  explicit RunLock(const std::string& dir) : path_(dir + "/.lock") {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw FileError(path_, "cannot open the run's lock file");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw FileError(dir, "another fhdrl_bench is writing this folder; wait for it or use another --out");
    }
  }
  ~RunLock() { ::close(fd_); }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace

std::vector<TrialRow> run_benchmark(const std::vector<TrialJob>& jobs, const ExplorationConfig& config,
                                    const BenchmarkOptions& options) {
  options.validate();
  config.validate();
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw FileError(options.out_dir, "cannot create the directory: " + ec.message());
  const RunLock lock(options.out_dir);  // before anything in the folder is read or written
  check_run_settings(options.out_dir, options.settings);
  const std::string csv_path = options.out_dir + "/trials.csv";

  std::set<TrialKey> done;
  for (const TrialRow& r : recorded_rows(csv_path, options.retry_failed)) done.insert(trial_key(r));
  std::vector<const TrialJob*> todo;
  BenchmarkProgress progress;
  progress.total = static_cast<int>(jobs.size());
  for (const TrialJob& j : jobs) {
    if (done.count(trial_key(j))) {
      ++progress.skipped;
    } else {
      todo.push_back(&j);
    }
  }
  progress.done = progress.skipped;

  TrialsCsvWriter writer(csv_path);
  TrialPool(std::move(todo), progress, config, options, writer).run();
  return read_trials_csv(csv_path);
}

}  // namespace fhdrl
