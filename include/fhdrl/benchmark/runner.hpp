#pragma once
/// Runs batches of exploration trials on worker threads, each finished trial committed at once as
/// one row of DIR/trials.csv (see trials_csv.hpp), so an interrupted run loses nothing and a rerun
/// skips what is done.
#include <fhdrl/benchmark/jobs.hpp>
#include <fhdrl/benchmark/progress.hpp>
#include <fhdrl/benchmark/trials_csv.hpp>
#include <fhdrl/exploration/exploration_config.hpp>

#include <functional>
#include <string>
#include <vector>

namespace fhdrl {

struct BenchmarkOptions {
  std::string out_dir;
  int jobs = 1;                        ///< worker threads (>= 1)
  bool retry_failed = false;           ///< rerun trials recorded as failed instead of skipping them
  std::string td3_weights;             ///< for td3 methods; empty: make_controller's fallbacks
  /// What decides the trials' outcomes besides (map, method, seed), as text (fhdrl_bench writes
  /// run_settings_text()). Kept in DIR/settings.txt; a run into a DIR whose settings differ is
  /// refused (ParameterError), so a resume never mixes results of two settings. Empty: no check.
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

/// Runs the jobs not yet in DIR/trials.csv on options.jobs threads, appending each row when its
/// trial ends. Returns every row of trials.csv afterwards. Throws FileError for an unwritable DIR.
std::vector<TrialRow> run_benchmark(const std::vector<TrialJob>& jobs, const ExplorationConfig& config,
                                    const BenchmarkOptions& options);

}  // namespace fhdrl
