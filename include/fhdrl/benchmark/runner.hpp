#pragma once
/// Batches of exploration trials (maps x methods x seeds) run on worker threads, each finished
/// trial committed at once as one row of DIR/trials.csv, so an interrupted run loses nothing and a
/// rerun skips what is done; deterministic shards; merging of shard directories.
#include <fhdrl/exploration/exploration_config.hpp>

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace fhdrl {

/// A benchmark method: a frontier selector with a local controller.
struct BenchmarkMethod {
  std::string name;        ///< "fh", "fh-td3", "nf", "cfe", "gdae", "fh-as-coded" or a sweep name
  std::string selector;    ///< make_selector() name
  std::string controller;  ///< make_controller() name
  std::optional<HeuristicConfig> heuristic;  ///< overrides the config's heuristic (sweeps)
};

/// The six named methods, in the paper's table order: nf, cfe, gdae, fh, fh-td3, fh-as-coded.
std::vector<std::string> benchmark_method_names();
/// The method of that name (fh = selector fh + classical, fh-td3 = selector fh + td3, the others
/// their selector + classical); sweep names (see sweep_method_name) too. Throws ParameterError
/// (field "--methods") naming the valid names.
BenchmarkMethod benchmark_method(const std::string& name);

/// One trial to run. `map` is the key in tables and paths (the YAML's file stem).
struct TrialJob {
  std::string map;
  std::string map_path;
  BenchmarkMethod method;
  std::uint64_t seed = 1;
};

/// Every (map, method, seed) for seeds 1..seeds, sorted by (map, method, seed). Map keys are the
/// YAML stems; two maps with one stem are a ParameterError (field "--maps").
std::vector<TrialJob> plan_trials(const std::vector<std::string>& map_paths, const std::vector<BenchmarkMethod>& methods,
                                  int seeds);

/// A deterministic slice: shard `index` (1-based, 1..count) of `count` takes sorted jobs
/// index-1, index-1+count, ... Shards are disjoint and together hold every job.
std::vector<TrialJob> shard_trials(const std::vector<TrialJob>& jobs, int index, int count);
/// Parses "I/N" (1 <= I <= N); throws ParameterError (field "--shard") otherwise.
std::pair<int, int> parse_shard(const std::string& text);

/// One line of trials.csv.
struct TrialRow {
  std::string map;
  std::string method;
  std::uint64_t seed = 0;
  std::string map_path;    ///< the YAML as given (for figures; not part of the outcome)
  std::string selector;
  std::string controller;
  bool failed = false;     ///< the trial threw; `error` holds the message, the metrics are zero
  bool completed = false;  ///< explored until no reachable frontier was left
  std::string end_reason;
  double time_s = 0.0;     ///< simulated seconds
  double distance_m = 0.0;
  double exploration_rate = 0.0;  ///< percent
  int collisions = 0;
  int goals = 0;
  int blacklisted = 0;
  int recoveries = 0;
  double wall_s = 0.0;     ///< wall-clock seconds
  std::string error;
};

/// Column names of trials.csv, in order.
std::vector<std::string> trial_csv_columns();
/// The header line of trials.csv (with "\n").
std::string trial_csv_header();
/// One CSV line (with "\n") for the row.
std::string trial_csv_line(const TrialRow& row);
/// True when two rows of the same key agree on everything a rerun reproduces (wall_s aside).
bool same_outcome(const TrialRow& a, const TrialRow& b);

/// The rows of a trials.csv text. A last line without its "\n" (a torn write) is dropped and
/// counted in *torn (when given). Columns are found by header name. Throws FormatError naming
/// `path` and the line for a malformed complete row.
std::vector<TrialRow> parse_trials_csv(const std::string& text, const std::string& path, int* torn = nullptr);
/// Reads DIR/trials.csv (no file: no rows). Torn last line as parse_trials_csv.
std::vector<TrialRow> read_trials_csv(const std::string& path, int* torn = nullptr);

/// Appends rows to a trials.csv from many threads. Opening repairs a torn last line (truncates it)
/// and writes the header to an empty file; each append is one write(2) of the whole line under a
/// mutex, so a crash leaves whole rows only.
class TrialsCsvWriter {
 public:
  /// Throws FileError naming the path when it cannot be opened or repaired.
  explicit TrialsCsvWriter(const std::string& path);
  ~TrialsCsvWriter();
  TrialsCsvWriter(const TrialsCsvWriter&) = delete;
  TrialsCsvWriter& operator=(const TrialsCsvWriter&) = delete;
  /// Commits one row; throws FileError when the write fails.
  void append(const TrialRow& row);

 private:
  std::string path_;
  int fd_ = -1;
  std::mutex mutex_;
};

/// Counts for a progress display; `eta_s` is negative until a trial has finished.
struct BenchmarkProgress {
  int total = 0;    ///< jobs in this run (shard), including those already done before
  int done = 0;     ///< finished now or before (failed ones included)
  int skipped = 0;  ///< already in trials.csv when the run started
  int running = 0;
  int failed = 0;
  double elapsed_s = 0.0;
  double eta_s = -1.0;
};

struct BenchmarkOptions {
  std::string out_dir;
  int jobs = 1;                        ///< worker threads (>= 1)
  bool retry_failed = false;           ///< rerun trials recorded as failed instead of skipping them
  std::string td3_weights;             ///< for td3 methods; empty: the shipped actor
  /// What decides the trials' outcomes besides (map, method, seed), as text (fhdrl_bench writes
  /// JSON: config file and its hash, time limit, weights and their hash). Kept in DIR/settings.txt;
  /// a run into a DIR whose settings differ is refused (ParameterError), so a resume never mixes
  /// results of two settings. Empty: no check.
  std::string settings;
  /// Called under a lock after every start and finish (from worker threads); may be empty.
  std::function<void(const BenchmarkProgress&)> on_progress;
  /// Throws ParameterError naming the field.
  void validate() const;
};

/// Runs one trial and writes its directory DIR/trials/<map>/<method>/seed_<n>/ (summary.json,
/// timeline.csv, trajectory.csv x_m,y_m). An exception becomes a failed row, never a throw.
TrialRow run_trial_job(const TrialJob& job, const ExplorationConfig& config, const std::string& out_dir,
                       const std::string& td3_weights = {});

/// DIR/trials/<map>/<method>/seed_<n> for a key.
std::string trial_dir(const std::string& out_dir, const std::string& map, const std::string& method, std::uint64_t seed);

/// Runs the jobs not yet in DIR/trials.csv on options.jobs threads, appending each row when its
/// trial ends. Returns every row of trials.csv afterwards. Throws FileError for an unwritable DIR.
std::vector<TrialRow> run_benchmark(const std::vector<TrialJob>& jobs, const ExplorationConfig& config,
                                    const BenchmarkOptions& options);

/// Union of the trials of several run directories into `out_dir` (trials.csv rewritten atomically,
/// per-trial directories copied). A key in several inputs must have the same outcome
/// (same_outcome), else ParameterError naming the key and the directories. Returns the merged rows.
std::vector<TrialRow> merge_benchmark_dirs(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace fhdrl
