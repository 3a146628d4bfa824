#include <fhdrl/core/error.hpp>
#include <fhdrl/learning/exploration_noise.hpp>

#include <algorithm>
#include <cmath>

namespace fhdrl {

void ExplorationNoise::validate() const {
  require(std::isfinite(sigma_start) && sigma_start >= 0.0, "exploration_noise.sigma_start", ">= 0", sigma_start);
  require(std::isfinite(sigma_min) && sigma_min >= 0.0 && sigma_min <= sigma_start, "exploration_noise.sigma_min",
          "in [0, sigma_start]", sigma_min);
  require(decay_steps >= 0, "exploration_noise.decay_steps", ">= 0", static_cast<double>(decay_steps));
}

double ExplorationNoise::sigma(std::int64_t step) const {
  if (step >= decay_steps) return sigma_min;
  const double progress = static_cast<double>(std::max<std::int64_t>(step, 0)) / static_cast<double>(decay_steps);
  return sigma_start + (sigma_min - sigma_start) * progress;
}

void ExplorationNoise::apply(float* action, int n, std::int64_t step, Rng& rng) const {
  const double s = sigma(step);
  for (int i = 0; i < n; ++i)
    action[i] = static_cast<float>(std::clamp(static_cast<double>(action[i]) + s * rng.normal(), -1.0, 1.0));
}

}  // namespace fhdrl
