#include <fhdrl/scoring/heuristic_config.hpp>

#include <fhdrl/core/error.hpp>

#include <cmath>
#include <string>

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
  auto finite_at_least = [](double v, double lo, const char* field) {
    require(std::isfinite(v) && v >= lo, field, "finite and >= " + std::to_string(lo), v);
  };
  finite_at_least(explore_lite_potential_scale, 0.0, "HeuristicConfig.explore_lite_potential_scale");
  finite_at_least(explore_lite_gain_scale, 0.0, "HeuristicConfig.explore_lite_gain_scale");
  finite_at_least(explore_lite_min_frontier_size_m, 0.0, "HeuristicConfig.explore_lite_min_frontier_size_m");
  require(std::isfinite(gain_range_m) && gain_range_m > 0.0, "HeuristicConfig.gain_range_m", "finite and > 0",
          gain_range_m);
  require(gain_rays >= 8 && gain_rays <= 100000, "HeuristicConfig.gain_rays", "in [8, 100000]", gain_rays);
  finite_at_least(gain_lambda, 0.0, "HeuristicConfig.gain_lambda");
  finite_at_least(tour_min_gain_m2, 0.0, "HeuristicConfig.tour_min_gain_m2");
  finite_at_least(tour_turn_cost_m_per_rad, 0.0, "HeuristicConfig.tour_turn_cost_m_per_rad");
  require(tour_exact_max >= 0 && tour_exact_max <= 16, "HeuristicConfig.tour_exact_max", "in [0, 16]", tour_exact_max);
  require(tour_max_viewpoints >= 1 && tour_max_viewpoints <= 1000, "HeuristicConfig.tour_max_viewpoints",
          "in [1, 1000]", tour_max_viewpoints);
  require(tour_distance_reuse >= 1, "HeuristicConfig.tour_distance_reuse", ">= 1", tour_distance_reuse);
  require(tour_neighbours >= 1, "HeuristicConfig.tour_neighbours", ">= 1", tour_neighbours);
}

}  // namespace fhdrl
