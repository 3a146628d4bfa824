#include <fhdrl/scoring/heuristic_config.hpp>

#include <fhdrl/core/error.hpp>

#include <cmath>

namespace fhdrl {

void HeuristicConfig::validate() const {
  require(std::isfinite(alpha) && alpha > 0.0, "HeuristicConfig.alpha", "finite and > 0", alpha);
  require(std::isfinite(beta) && beta > 0.0, "HeuristicConfig.beta", "finite and > 0", beta);
  require(gamma >= 0.0 && gamma <= 1.0, "HeuristicConfig.gamma", "in [0, 1]", gamma);
  require(std::isfinite(cfe_lambda) && cfe_lambda >= 0.0, "HeuristicConfig.cfe_lambda", "finite and >= 0",
          cfe_lambda);
  require(std::isfinite(cfe_sensor_range_m) && cfe_sensor_range_m > 0.0, "HeuristicConfig.cfe_sensor_range_m",
          "finite and > 0", cfe_sensor_range_m);
  require(std::isfinite(gdae_l1_m) && gdae_l1_m > 0.0, "HeuristicConfig.gdae_l1_m", "finite and > 0", gdae_l1_m);
  require(std::isfinite(gdae_l2_m) && gdae_l2_m > 0.0, "HeuristicConfig.gdae_l2_m", "finite and > 0", gdae_l2_m);
  require(gdae_kernel_cells > 0, "HeuristicConfig.gdae_kernel_cells", "> 0", gdae_kernel_cells);
}

}  // namespace fhdrl
