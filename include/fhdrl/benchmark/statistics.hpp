#pragma once
/// Statistics of a run's trials per (method, map): avg, min, max and sigma of distance, time,
/// exploration rate and collisions, and the ratios to nf.
#include <fhdrl/benchmark/reference_tour.hpp>
#include <fhdrl/benchmark/trials_csv.hpp>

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
  /// Per trial: collisions with moving obstacles per 100 simulated seconds of exploration.
  SampleStats moving_collisions_per_100s;
  std::optional<double> distance_ratio_nf;  ///< mean distance / nf's mean distance on the map
  std::optional<double> time_ratio_nf;      ///< mean time / nf's mean time on the map
  /// Mean over the trials of distance / the reference tour's distance of the trial's seed (only
  /// with references; the reference is an upper bound on the optimal watchman route).
  std::optional<double> distance_ratio_reference;
};

/// Groups per (method, map) in the given orders (methods/maps absent from rows are skipped).
/// Failed trials count in `trials` and `failed` only. Ratios need nf with a nonzero mean; the
/// reference ratio needs `references` (may be null) with a positive distance for the trial's seed.
std::vector<MethodMapStats> summarize_trials(const std::vector<TrialRow>& rows, const std::vector<std::string>& methods,
                                             const std::vector<std::string>& maps,
                                             const std::vector<ReferenceRow>* references = nullptr);

/// The group of (method, map) in `stats`, or nullptr.
const MethodMapStats* find_stats(const std::vector<MethodMapStats>& stats, const std::string& method,
                                 const std::string& map);

/// The method and map orders of a set of rows: named methods in benchmark_method_names() order,
/// then others alphabetically; maps alphabetically.
std::vector<std::string> methods_in(const std::vector<TrialRow>& rows);
std::vector<std::string> maps_in(const std::vector<TrialRow>& rows);

}  // namespace fhdrl
