#pragma once
/// Gaussian exploration noise whose standard deviation decays linearly with the step count.
#include <fhdrl/core/rng.hpp>

#include <cstdint>

namespace fhdrl {

struct ExplorationNoise {
  double sigma_start = 1.0;    ///< std-dev at step 0, in normalised action units ([-1, 1] range)
  double sigma_min = 0.1;      ///< floor reached after decay_steps
  std::int64_t decay_steps = 500000;

  /// Throws ParameterError unless 0 <= sigma_min <= sigma_start (finite) and decay_steps >= 0.
  void validate() const;

  /// Std-dev at an environment step: linear from sigma_start to sigma_min over decay_steps, then flat.
  double sigma(std::int64_t step) const;

  /// Adds N(0, sigma(step)) to each of the n action components in place and clips them to [-1, 1].
  void apply(float* action, int n, std::int64_t step, Rng& rng) const;
};

}  // namespace fhdrl
