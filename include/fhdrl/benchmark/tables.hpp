#pragma once
/// The paper-style comparison table (methods x maps: avg, min, max, sigma of distance, time and
/// exploration rate; collisions; ratio to nf) and the heuristic sweep ranking.
#include <fhdrl/exploration/benchmark.hpp>
#include <fhdrl/scoring/heuristic_config.hpp>

#include <optional>
#include <string>
#include <vector>

namespace fhdrl {

/// avg, min, max and sample standard deviation (n - 1 in the denominator; 0 for n <= 1).
struct SampleStats {
  int n = 0;
  double mean = 0.0;
  double min = 0.0;
  double max = 0.0;
  double stddev = 0.0;
};
/// Statistics of the values (all zero for none).
SampleStats sample_stats(const std::vector<double>& values);

/// One cell group of the table: a method on a map, over its trials that did not fail.
struct MethodMapStats {
  std::string method;
  std::string map;
  int trials = 0;     ///< rows, failed included
  int failed = 0;
  int completed = 0;
  SampleStats distance_m;
  SampleStats time_s;
  SampleStats exploration_rate;
  SampleStats collisions;
  std::optional<double> distance_ratio_nf;  ///< mean distance / nf's mean distance on the map
  std::optional<double> time_ratio_nf;      ///< mean time / nf's mean time on the map
};

/// Groups per (method, map) in the given orders (methods/maps absent from rows are skipped).
/// Failed trials count in `trials` and `failed` only. Ratios need nf with a nonzero mean.
std::vector<MethodMapStats> summarize_trials(const std::vector<TrialRow>& rows, const std::vector<std::string>& methods,
                                             const std::vector<std::string>& maps);

/// The method and map orders of a set of rows: named methods in benchmark_method_names() order,
/// then others alphabetically; maps alphabetically.
std::vector<std::string> methods_in(const std::vector<TrialRow>& rows);
std::vector<std::string> maps_in(const std::vector<TrialRow>& rows);

/// table.md: one block per quantity (distance, time, exploration rate, collisions, ratios to nf),
/// rows = methods, column groups = maps; the paper's numbers for scenario1..3 beside ours, labelled.
std::string table_markdown(const std::vector<MethodMapStats>& stats, const std::vector<std::string>& methods,
                           const std::vector<std::string>& maps);
/// table.csv: one row per (method, map) with every statistic.
std::string table_csv(const std::vector<MethodMapStats>& stats);

/// One axis of a sweep: "alpha=1.0:1.6:2.5" (name = alpha | beta | gamma, values ':'-separated).
struct SweepAxis {
  std::string name;
  std::vector<double> values;
};
/// Parses one or more axes separated by ',' (e.g. "alpha=1:1.6,gamma=0.2:0.4"); throws
/// ParameterError (field "--sweep") naming the bad part.
std::vector<SweepAxis> parse_sweep(const std::string& text);
/// Every combination of the axes over `base` (axes not given keep base's value), as fh methods
/// named by sweep_method_name. Throws ParameterError for a repeated axis or an invalid setting.
std::vector<BenchmarkMethod> sweep_methods(const std::vector<SweepAxis>& axes, const HeuristicConfig& base);
/// "fh_a<alpha>_b<beta>_g<gamma>" (%g numbers): usable as a directory name.
std::string sweep_method_name(const HeuristicConfig& h);
/// The inverse of sweep_method_name (nullopt for other names).
std::optional<HeuristicConfig> parse_sweep_method_name(const std::string& name);

/// sweep.csv / sweep.md: every sweep method of the rows ranked by mean time over all its trials,
/// with the mean distance and its rank, per-map mean times, and the best marked. A trial is
/// "short" when it failed, hit the time limit, or ended (no reachable frontier) with less than
/// `full_rate` percent explored; in both rankings settings with fewer short trials come first, so
/// stopping early never wins.
std::string sweep_csv(const std::vector<TrialRow>& rows, double full_rate = 95.0);
std::string sweep_markdown(const std::vector<TrialRow>& rows, double full_rate = 95.0);

}  // namespace fhdrl
