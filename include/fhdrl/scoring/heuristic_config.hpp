#pragma once
/// Parameters of the frontier heuristics (paper defaults; REFERENCE.md for the baselines).
namespace fhdrl {

struct HeuristicConfig {
  double alpha = 1.6;  ///< D: where the slope begins, metres (> 0)
  double beta = 4.9;   ///< D: its steepness, metres (> 0)
  double gamma = 0.4;  ///< h = γ·D + (1 − γ)·O, in [0, 1] (the paper advises γ <= 1/2)

  double cfe_lambda = 0.5;          ///< CFE: path-cost decay λ, 1/metres (>= 0)
  double cfe_sensor_range_m = 3.5;  ///< CFE: information gain counted within this range of the goal, metres (> 0)
  double gdae_l1_m = 5.0;           ///< GDAE: l1, metres (> 0)
  double gdae_l2_m = 10.0;          ///< GDAE: l2, metres (> 0)
  int gdae_kernel_cells = 14;       ///< GDAE: side of the square kernel at the centroid, cells (> 0)

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

}  // namespace fhdrl
