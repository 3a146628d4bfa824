#pragma once
/// Parameters of the frontier heuristics (paper defaults; docs/design/references.md for the baselines).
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

  /// explore_lite (m-explore-ros2): cost = potential_scale · distance · resolution − gain_scale ·
  /// cells · resolution, with the values of its shipped params.yaml (the code's own defaults are
  /// 1e-3 / 1.0 / 0.5).
  double explore_lite_potential_scale = 3.0;
  double explore_lite_gain_scale = 1.0;
  double explore_lite_min_frontier_size_m = 0.75;  ///< cells · resolution below this: never a goal

  /// gain and tour: a viewpoint's information gain is the unknown area its lidar would see
  /// (InformationGain), utility = gain · e^(−gain_lambda · path distance).
  double gain_range_m = 3.5;   ///< the lidar's range, metres
  int gain_rays = 360;         ///< rays cast from each viewpoint
  double gain_lambda = 0.25;   ///< 1/metres: a viewpoint 4 m farther must see e times more
  /// tour: viewpoints that see less unknown area than this (m²) are left out of the tour until
  /// nothing else is left. 0 (the default) makes every frontier a stop: exploration has to clear
  /// them all anyway, and leaving the small ones behind means coming back for them (0.25 m²
  /// travelled 1.24x nearest-frontier's distance on scenarios II-III, seeds 1-3; 0: 0.95x).
  double tour_min_gain_m2 = 0.0;
  /// tour: metres of travel one radian of turning from the robot's heading costs (the waffle_pi
  /// covers 0.26 m in the time it turns 1.82 rad: 0.14 m/rad).
  double tour_turn_cost_m_per_rad = 0.14;
  int tour_exact_max = 12;        ///< viewpoints up to which the tour is solved exactly (Held–Karp, <= 16)
  int tour_max_viewpoints = 24;   ///< the nearest this many viewpoints (by path) make up the tour
  /// selections a viewpoint-to-viewpoint distance is reused for while both goal cells stay (a goal
  /// cell moves when its frontier changes; 1, 5 and 50 gave the same tours on scenarios II-III,
  /// tb_stage_maze and aws_small_house, seeds 1-3, and 50 the least work)
  int tour_distance_reuse = 50;
  /// tour: each viewpoint's exact path distances go to its this many nearest viewpoints; the other
  /// pairs cost the way through the robot (an upper bound).
  int tour_neighbours = 8;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

}  // namespace fhdrl
