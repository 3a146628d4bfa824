#pragma once
/// The full-knowledge reference tour: with the whole map known, a short route from the start that
/// brings (nearly) every explorable cell within the lidar's range and line of sight. It is a
/// heuristic route that knew the map (greedy viewpoint cover + open-tour ordering), so its length
/// is an UPPER bound on the optimal watchman route, not a lower bound: a trial may beat it.
#include <fhdrl/benchmark/trials_csv.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/types.hpp>
#include <fhdrl/exploration/exploration_config.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fhdrl {

struct ReferenceTourConfig {
  double viewpoint_spacing_m = 0.35;  ///< metres: one viewpoint candidate per lattice block of this side
  double coverage_target = 0.99;      ///< fraction (0, 1] of the explorable cells the viewpoints must see
  double lidar_range_m = 3.5;         ///< metres
  int lidar_rays = 360;               ///< rays over a full turn from each viewpoint
  double top_speed_mps = 0.26;        ///< m/s: time_s = distance_m / top_speed_mps
  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// The lidar range and beams (sim.lidar) and the top speed (sim.robot.max_v) of an exploration
/// config, over the defaults of the other fields, so a reference matches the trials' robot.
ReferenceTourConfig reference_tour_config(const ExplorationConfig& config);

struct ReferenceTour {
  double distance_m = 0.0;  ///< metres: sum of the path distances along the tour
  double time_s = 0.0;      ///< seconds: distance_m at the top speed (no turning, no acceleration)
  /// Map frame, metres, in tour order; viewpoints[0] is the start position (its view counts).
  std::vector<Vec2> viewpoints;
  double covered_fraction = 0.0;  ///< fraction of the explorable cells the viewpoints see
  bool reached_target = false;    ///< covered_fraction >= coverage_target (else no candidate saw more)
  bool exact_order = false;       ///< the tour order is optimal for these viewpoints (Held-Karp)
  std::size_t explorable_cells = 0;  ///< cells, ExplorableArea of the ground truth and start
  std::size_t covered_cells = 0;     ///< cells
  std::size_t candidates = 0;        ///< viewpoint candidates considered
};

/// The reference tour on `ground_truth` (cells, map frame) from `start` (map frame), over the
/// costmap inflate(ground_truth, config.inflation) and the ExplorableArea the trials count against.
/// Rays stop at the first cell that is not free (occupied, unknown or off the map), as the
/// simulated lidar does. Memory is O(cells + candidates): coverages are recast, never stored.
/// Throws ParameterError for a bad `reference` field or a start the robot centre may not occupy.
ReferenceTour reference_tour(const OccupancyGrid& ground_truth, const ExplorationConfig& config, const Pose2& start,
                             const ReferenceTourConfig& reference);

/// One line of a benchmark's reference.csv: the reference tour of a map from a seed's start.
struct ReferenceRow {
  std::string map;
  std::uint64_t seed = 0;
  double distance_m = 0.0;  ///< metres; an upper bound on the optimal watchman route
  double time_s = 0.0;      ///< seconds at top speed
  int viewpoints = 0;       ///< the start included
};

/// The reference of every (map, seed) in `rows`, from default_start_pose(map, config, seed) as the
/// trials start, on up to `jobs` threads, sorted by (map, seed). Throws for an unloadable map.
std::vector<ReferenceRow> benchmark_references(const std::vector<TrialRow>& rows, const ExplorationConfig& config,
                                               int jobs = 1);
/// reference.csv: map,seed,reference_distance_m,reference_time_s,viewpoints.
std::string reference_csv(const std::vector<ReferenceRow>& rows);

}  // namespace fhdrl
