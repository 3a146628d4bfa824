#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/benchmark.hpp>
#include <fhdrl/exploration/benchmark_table.hpp>
#include <fhdrl/exploration/controller_factory.hpp>
#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/exploration/trial_report.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/csv.hpp>
#include <fhdrl/io/map_io.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <thread>
#include <tuple>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::vector<std::string> row_fields(const TrialRow& r) {
  return {r.map,
          r.method,
          std::to_string(r.seed),
          r.failed ? "failed" : "ok",
          r.completed ? "1" : "0",
          fmt(r.time_s),
          fmt(r.distance_m),
          fmt(r.exploration_rate),
          std::to_string(r.collisions),
          std::to_string(r.goals),
          std::to_string(r.blacklisted),
          std::to_string(r.recoveries),
          fmt(r.wall_s),
          r.selector,
          r.controller,
          r.end_reason,
          r.error,
          r.map_path};
}

// Index of wall_s and map_path in row_fields: the two fields a rerun need not reproduce.
constexpr std::size_t kWallField = 12;
constexpr std::size_t kMapPathField = 17;

auto key_of(const TrialRow& r) { return std::make_tuple(r.map, r.method, r.seed); }
auto key_of(const TrialJob& j) { return std::make_tuple(j.map, j.method.name, j.seed); }
std::string key_text(const TrialRow& r) { return r.map + "/" + r.method + "/seed " + std::to_string(r.seed); }

double to_double(const std::string& s, const std::string& path, std::size_t line, const std::string& column) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw FormatError(path, "line " + std::to_string(line) + ": column " + column + ": expected a number, got '" + s + "'");
}

}  // namespace

std::vector<std::string> benchmark_method_names() { return {"nf", "cfe", "gdae", "fh", "fh-td3", "fh-as-coded"}; }

BenchmarkMethod benchmark_method(const std::string& name) {
  if (name == "fh") return {name, "fh", "classical", std::nullopt};
  if (name == "fh-td3") return {name, "fh", "td3", std::nullopt};
  if (name == "nf" || name == "cfe" || name == "gdae" || name == "fh-as-coded") return {name, name, "classical", std::nullopt};
  if (auto h = parse_sweep_method_name(name)) return {name, "fh", "classical", h};
  std::string names;
  for (const auto& n : benchmark_method_names()) names += (names.empty() ? "" : ", ") + n;
  throw ParameterError("--methods", "unknown method '" + name + "'; valid: " + names);
}

std::vector<TrialJob> plan_trials(const std::vector<std::string>& map_paths, const std::vector<BenchmarkMethod>& methods,
                                  int seeds) {
  require(seeds >= 1, "--seeds", ">= 1", seeds);
  std::map<std::string, std::string> stems;
  std::vector<TrialJob> jobs;
  for (const std::string& path : map_paths) {
    const std::string stem = fs::path(path).stem().string();
    const auto [it, fresh] = stems.emplace(stem, path);
    if (!fresh) {
      if (it->second == path) continue;
      throw ParameterError("--maps", "'" + path + "' and '" + it->second + "' share the key '" + stem + "'");
    }
    for (const BenchmarkMethod& m : methods)
      for (int s = 1; s <= seeds; ++s) jobs.push_back({stem, path, m, static_cast<std::uint64_t>(s)});
  }
  std::sort(jobs.begin(), jobs.end(), [](const TrialJob& a, const TrialJob& b) { return key_of(a) < key_of(b); });
  jobs.erase(std::unique(jobs.begin(), jobs.end(), [](const TrialJob& a, const TrialJob& b) { return key_of(a) == key_of(b); }),
             jobs.end());
  return jobs;
}

std::vector<TrialJob> shard_trials(const std::vector<TrialJob>& jobs, int index, int count) {
  require(count >= 1, "--shard", "N >= 1", count);
  require(index >= 1 && index <= count, "--shard", "I in 1..N", index);
  std::vector<TrialJob> out;
  for (std::size_t i = static_cast<std::size_t>(index - 1); i < jobs.size(); i += static_cast<std::size_t>(count))
    out.push_back(jobs[i]);
  return out;
}

std::pair<int, int> parse_shard(const std::string& text) {
  int i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &i, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || i < 1 || i > n)
    throw ParameterError("--shard", "expected I/N with 1 <= I <= N (e.g. 2/4), got '" + text + "'");
  return {i, n};
}

std::vector<std::string> trial_csv_columns() {
  return {"map",        "method", "seed",     "status",     "completed", "time_s",     "distance_m",
          "exploration_rate", "collisions", "goals", "blacklisted", "recoveries", "wall_s", "selector",
          "controller", "end_reason", "error", "map_path"};
}

std::string trial_csv_header() { return csv_row(trial_csv_columns()); }
std::string trial_csv_line(const TrialRow& row) { return csv_row(row_fields(row)); }

bool same_outcome(const TrialRow& a, const TrialRow& b) {
  auto fa = row_fields(a), fb = row_fields(b);
  for (std::size_t i = 0; i < fa.size(); ++i)
    if (i != kWallField && i != kMapPathField && fa[i] != fb[i]) return false;
  return true;
}

std::vector<TrialRow> parse_trials_csv(const std::string& text, const std::string& path, int* torn) {
  if (torn) *torn = 0;
  std::string whole = text;
  if (!whole.empty() && whole.back() != '\n') {
    // The last write was cut short: everything after the last line break is a partial row.
    const auto cut = whole.find_last_of('\n');
    whole.erase(cut == std::string::npos ? 0 : cut + 1);
    if (torn) *torn = 1;
  }
  std::vector<std::vector<std::string>> table;
  try {
    table = parse_csv(whole);
  } catch (const FormatError& e) {
    throw FormatError(path, e.what());
  }
  std::vector<TrialRow> rows;
  if (table.empty()) return rows;
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < table[0].size(); ++i) col[table[0][i]] = i;
  for (const char* required : {"map", "method", "seed", "status", "completed", "time_s", "distance_m", "exploration_rate",
                               "collisions", "goals", "blacklisted", "wall_s"})
    if (!col.count(required)) throw FormatError(path, std::string("header lacks the column '") + required + "'");
  for (std::size_t li = 1; li < table.size(); ++li) {
    const auto& f = table[li];
    const std::size_t line = li + 1;
    if (f.size() == 1 && f[0].empty()) continue;
    if (f.size() != table[0].size())
      throw FormatError(path, "line " + std::to_string(line) + ": expected " + std::to_string(table[0].size()) +
                                  " fields, got " + std::to_string(f.size()));
    auto get = [&](const std::string& c) -> std::string { return col.count(c) ? f[col.at(c)] : std::string(); };
    auto num = [&](const std::string& c) { return to_double(get(c), path, line, c); };
    TrialRow r;
    r.map = get("map");
    r.method = get("method");
    r.seed = static_cast<std::uint64_t>(num("seed"));
    r.map_path = get("map_path");
    r.selector = get("selector");
    r.controller = get("controller");
    const std::string status = get("status");
    if (status != "ok" && status != "failed")
      throw FormatError(path, "line " + std::to_string(line) + ": status must be ok or failed, got '" + status + "'");
    r.failed = status == "failed";
    r.completed = get("completed") == "1";
    r.end_reason = get("end_reason");
    r.time_s = num("time_s");
    r.distance_m = num("distance_m");
    r.exploration_rate = num("exploration_rate");
    r.collisions = static_cast<int>(num("collisions"));
    r.goals = static_cast<int>(num("goals"));
    r.blacklisted = static_cast<int>(num("blacklisted"));
    if (col.count("recoveries")) r.recoveries = static_cast<int>(num("recoveries"));
    r.wall_s = num("wall_s");
    r.error = get("error");
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<TrialRow> read_trials_csv(const std::string& path, int* torn) {
  if (torn) *torn = 0;
  if (!fs::exists(path)) return {};
  return parse_trials_csv(read_file(path), path, torn);
}

TrialsCsvWriter::TrialsCsvWriter(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FileError(path, std::string("cannot open for appending: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw FileError(path, std::string("cannot stat: ") + std::strerror(errno));
  if (st.st_size > 0) {
    const std::string text = read_file(path);
    if (text.back() != '\n') {
      const auto cut = text.find_last_of('\n');
      const off_t keep = cut == std::string::npos ? 0 : static_cast<off_t>(cut + 1);
      if (::ftruncate(fd_, keep) != 0) throw FileError(path, std::string("cannot cut a torn last line: ") + std::strerror(errno));
      if (keep == 0) st.st_size = 0;
    }
    // Rows are appended in this version's column order; a file from another version is rewritten
    // in it first (read by column name), so old and new rows never share a file in two layouts.
    const std::string header = trial_csv_header();
    if (st.st_size > 0 && text.compare(0, header.size(), header) != 0) {
      std::string rewritten = header;
      for (const TrialRow& r : parse_trials_csv(text, path)) rewritten += trial_csv_line(r);
      ::close(fd_);
      fd_ = -1;
      write_file_atomically(path, rewritten);
      fd_ = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
      if (fd_ < 0) throw FileError(path, std::string("cannot reopen for appending: ") + std::strerror(errno));
    }
  }
  if (st.st_size == 0) {
    const std::string header = trial_csv_header();
    if (::write(fd_, header.data(), header.size()) != static_cast<ssize_t>(header.size()))
      throw FileError(path, std::string("cannot write the header: ") + std::strerror(errno));
  }
}

TrialsCsvWriter::~TrialsCsvWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void TrialsCsvWriter::append(const TrialRow& row) {
  const std::string line = trial_csv_line(row);
  std::lock_guard<std::mutex> lock(mutex_);
  // One write(2) of the whole line with O_APPEND: a crash leaves it complete or absent (a partial
  // write on a full disk is the torn tail the next open repairs).
  const ssize_t n = ::write(fd_, line.data(), line.size());
  if (n != static_cast<ssize_t>(line.size())) throw FileError(path_, std::string("cannot append a row: ") + std::strerror(errno));
}

void BenchmarkOptions::validate() const {
  if (out_dir.empty()) throw ParameterError("--out", "must name a directory");
  require(jobs >= 1, "--jobs", ">= 1", jobs);
}

std::string trial_dir(const std::string& out_dir, const std::string& map, const std::string& method, std::uint64_t seed) {
  return out_dir + "/trials/" + map + "/" + method + "/seed_" + std::to_string(seed);
}

TrialRow run_trial_job(const TrialJob& job, const ExplorationConfig& base, const std::string& out_dir,
                       const std::string& td3_weights) {
  TrialRow row;
  row.map = job.map;
  row.method = job.method.name;
  row.seed = job.seed;
  row.map_path = job.map_path;
  row.selector = job.method.selector;
  row.controller = job.method.controller;
  const auto wall_start = std::chrono::steady_clock::now();
  try {
    ExplorationConfig config = base;
    config.selector = job.method.selector;
    if (job.method.heuristic) config.heuristic = *job.method.heuristic;
    config.validate();
    const LoadedMap map = load_map(job.map_path);
    const Pose2 start = default_start_pose(map.grid, config, job.seed);
    auto controller = make_controller(job.method.controller, config,
                                      job.method.controller == "td3" ? td3_weights : std::string());
    ExplorationTrial trial(map.grid, config, start, job.seed, std::move(controller));
    const TrialResult& result = trial.run();
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    row.completed = result.completed;
    row.end_reason = result.end_reason;
    row.time_s = result.time_s;
    row.distance_m = result.distance_m;
    row.exploration_rate = result.exploration_rate;
    row.collisions = result.collisions;
    row.goals = result.goals;
    row.blacklisted = result.blacklisted;
    row.recoveries = result.recoveries;

    const std::string dir = trial_dir(out_dir, job.map, job.method.name, job.seed);
    fs::create_directories(dir);
    write_trial_report(dir, result, TrialInfo{job.map_path, job.method.selector, job.method.controller, job.seed, start, row.wall_s});
    std::string traj = "x_m,y_m\n";
    char buf[64];
    for (const Vec2& p : result.trajectory) {
      std::snprintf(buf, sizeof buf, "%.3f,%.3f\n", p.x(), p.y());
      traj += buf;
    }
    write_file_atomically(dir + "/trajectory.csv", traj);
  } catch (const std::exception& e) {
    // Metrics of a half-run trial mean nothing: keep only the key and the message.
    row.completed = false;
    row.end_reason.clear();
    row.time_s = row.distance_m = row.exploration_rate = 0.0;
    row.collisions = row.goals = row.blacklisted = row.recoveries = 0;
    row.failed = true;
    row.error = e.what();
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  }
  return row;
}

std::vector<TrialRow> run_benchmark(const std::vector<TrialJob>& jobs, const ExplorationConfig& config,
                                    const BenchmarkOptions& options) {
  options.validate();
  config.validate();
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw FileError(options.out_dir, "cannot create the directory: " + ec.message());
  const std::string csv_path = options.out_dir + "/trials.csv";
  if (!options.settings.empty()) {
    const std::string settings_path = options.out_dir + "/settings.txt";
    if (fs::exists(settings_path)) {
      const std::string recorded = read_file(settings_path);
      auto trimmed = [](std::string s) {
        while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
        return s;
      };
      if (recorded != options.settings)
        throw ParameterError("--out", options.out_dir + " holds trials run with other settings (" + settings_path +
                                          ": " + trimmed(recorded) + "; now: " + trimmed(options.settings) +
                                          "); rerun with the same --config, --time-limit and --weights, or use another --out");
    } else {
      write_file_atomically(settings_path, options.settings);
    }
  }

  std::vector<TrialRow> existing = read_trials_csv(csv_path);
  if (options.retry_failed && std::any_of(existing.begin(), existing.end(), [](const TrialRow& r) { return r.failed; })) {
    existing.erase(std::remove_if(existing.begin(), existing.end(), [](const TrialRow& r) { return r.failed; }), existing.end());
    std::string text = trial_csv_header();
    for (const TrialRow& r : existing) text += trial_csv_line(r);
    write_file_atomically(csv_path, text);
  }
  std::set<std::tuple<std::string, std::string, std::uint64_t>> done;
  for (const TrialRow& r : existing) done.insert(key_of(r));

  std::vector<const TrialJob*> todo;
  BenchmarkProgress progress;
  progress.total = static_cast<int>(jobs.size());
  for (const TrialJob& j : jobs) {
    if (done.count(key_of(j))) {
      ++progress.skipped;
    } else {
      todo.push_back(&j);
    }
  }
  progress.done = progress.skipped;

  TrialsCsvWriter writer(csv_path);
  std::mutex progress_mutex;
  const auto start = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  int finished_now = 0;
  auto report = [&]() {
    progress.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int left = progress.total - progress.done;
    progress.eta_s = finished_now > 0 ? progress.elapsed_s / finished_now * left : -1.0;
    if (options.on_progress) options.on_progress(progress);
  };
  {
    std::lock_guard<std::mutex> lock(progress_mutex);
    report();
  }
  std::exception_ptr write_error;
  auto worker = [&]() {
    for (std::size_t i; (i = next.fetch_add(1)) < todo.size();) {
      {
        std::lock_guard<std::mutex> lock(progress_mutex);
        if (write_error) return;
        ++progress.running;
        report();
      }
      const TrialRow row = run_trial_job(*todo[i], config, options.out_dir, options.td3_weights);
      std::lock_guard<std::mutex> lock(progress_mutex);
      --progress.running;
      try {
        writer.append(row);
      } catch (...) {
        write_error = std::current_exception();
        return;
      }
      ++progress.done;
      ++finished_now;
      if (row.failed) ++progress.failed;
      report();
    }
  };
  const int threads = std::max(1, std::min<int>(options.jobs, static_cast<int>(todo.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (write_error) std::rethrow_exception(write_error);
  return read_trials_csv(csv_path);
}

std::vector<TrialRow> merge_benchmark_dirs(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw ParameterError("--merge", "needs at least one directory");
  std::map<std::tuple<std::string, std::string, std::uint64_t>, std::pair<TrialRow, std::string>> merged;
  for (const std::string& dir : dirs) {
    const std::string csv = dir + "/trials.csv";
    if (!fs::exists(csv)) throw FileError(csv, "no trials.csv in a directory to merge");
    for (TrialRow& r : read_trials_csv(csv)) {
      const auto key = key_of(r);
      auto it = merged.find(key);
      if (it == merged.end()) {
        merged.emplace(key, std::make_pair(std::move(r), dir));
      } else if (!same_outcome(it->second.first, r)) {
        throw ParameterError("--merge", "trial " + key_text(r) + " differs between " + it->second.second + " and " + dir);
      }
    }
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw FileError(out_dir, "cannot create the directory: " + ec.message());
  std::vector<TrialRow> rows;
  std::string text = trial_csv_header();
  for (auto& [key, entry] : merged) {
    const TrialRow& r = entry.first;
    const std::string from = trial_dir(entry.second, r.map, r.method, r.seed);
    const std::string to = trial_dir(out_dir, r.map, r.method, r.seed);
    if (fs::exists(from) && fs::weakly_canonical(from) != fs::weakly_canonical(to)) {
      fs::create_directories(to);
      fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
      if (ec) throw FileError(to, "cannot copy the trial directory from " + from + ": " + ec.message());
    }
    text += trial_csv_line(r);
    rows.push_back(r);
  }
  write_file_atomically(out_dir + "/trials.csv", text);
  return rows;
}

}  // namespace fhdrl
