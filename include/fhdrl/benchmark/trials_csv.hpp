#pragma once
/// The trials CSV store of a run directory: DIR/trials.csv holds one row per finished trial,
/// appended at once, so an interrupted run loses nothing and a rerun skips what is done; merging
/// of shard directories.
#include <fhdrl/benchmark/jobs.hpp>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace fhdrl {

/// One line of trials.csv.
struct TrialRow {
  std::string map;
  std::string method;
  std::uint64_t seed = 0;
  std::string map_path;    ///< the YAML as given (for figures; not part of the outcome)
  std::string selector;
  std::string controller;  ///< to_string() of the method's ControllerKind
  bool failed = false;     ///< the trial threw; `error` holds the message, the metrics are zero
  bool completed = false;  ///< explored until no reachable frontier was left
  std::string end_reason;
  double time_s = 0.0;     ///< simulated seconds
  double distance_m = 0.0;
  double exploration_rate = 0.0;  ///< percent
  int collisions = 0;      ///< contact episodes, static and dynamic
  int dynamic_collisions = 0;  ///< of those, with moving obstacles
  int goals = 0;
  int blacklisted = 0;
  int recoveries = 0;
  double wall_s = 0.0;     ///< wall-clock seconds
  std::string error;
};

/// The key of a row.
TrialKey trial_key(const TrialRow& row);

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
/// Replaces the file atomically with the header and the rows.
void write_trials_csv(const std::string& path, const std::vector<TrialRow>& rows);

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

/// Union of the trials of several run directories into `out_dir` (trials.csv rewritten atomically,
/// per-trial directories copied). A key in several inputs must have the same outcome
/// (same_outcome), else ParameterError naming the key and the directories. Returns the merged rows.
std::vector<TrialRow> merge_benchmark_dirs(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace fhdrl
