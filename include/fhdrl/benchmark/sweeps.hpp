#pragma once
/// Sweeps of the FH heuristic's alpha, beta, gamma: the axes, the fh methods of every combination,
/// and the ranking of their trials.
#include <fhdrl/benchmark/jobs.hpp>
#include <fhdrl/benchmark/trials_csv.hpp>
#include <fhdrl/scoring/heuristic_config.hpp>

#include <optional>
#include <string>
#include <vector>

namespace fhdrl {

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
/// True when some row is of a sweep method.
bool has_sweep_rows(const std::vector<TrialRow>& rows);

/// sweep.csv / sweep.md: every sweep method of the rows ranked by mean time over all its trials,
/// with the mean distance and its rank, per-map mean times, and the best marked. A trial is
/// "short" when it failed, hit the time limit, or ended (no reachable frontier) with less than
/// `full_rate` percent explored; in both rankings settings with fewer short trials come first, so
/// stopping early never wins.
std::string sweep_csv(const std::vector<TrialRow>& rows, double full_rate = 95.0);
std::string sweep_markdown(const std::vector<TrialRow>& rows, double full_rate = 95.0);

}  // namespace fhdrl
