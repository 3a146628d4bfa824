#pragma once
/// Detects and clusters frontiers and finds a reachable goal point for each.
#include <fhdrl/core/costmap.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/frontier/frontier.hpp>
#include <fhdrl/frontier/path_distance.hpp>

#include <cstdint>
#include <vector>

namespace fhdrl {

struct FrontierConfig {
  double min_size_m = 0.75;            ///< frontiers with length_m below this are dropped, metres
  double goal_search_radius_m = 1.5;   ///< goal points are searched within this distance of the centroid, metres
  double start_search_radius_m = 0.5;  ///< see PathDistanceField::compute, metres
  /// Clusters in which more than this fraction of cells lie within two cells of an occupied cell
  /// are dropped: they are the unknown insides of walls seen through cells that grazing rays
  /// cleared, which no viewpoint can explore. A cluster whose other cells alone are as long as the
  /// open part of a minimum-size frontier between two walls (min_size_m less the two cells at
  /// each end that touch them) is kept all the same: a real frontier joined by such a run.
  /// 1 keeps every cluster (the paper's Algorithm 1 alone).
  double max_wall_contact_fraction = 0.5;
  /// A cluster shorter than min_size_m is kept when it spans a passage: at least this long, nearly
  /// straight (its two ends at least 80 % of its length apart) and with an occupied cell next to
  /// each end. That is the frontier across a corridor narrower than min_size_m, the only way into
  /// it. The default 0.5 m is the narrowest passage in which the robot can still turn on the spot
  /// (planner.turn_clearance_m 0.26 m from both walls' cell centres, less a cell), so a frontier
  /// kept by it is one the robot can drive into and look round from. 0 turns the rule off.
  double min_passage_m = 0.5;
  /// Throws ParameterError naming the field and value when a field is negative or not finite.
  void validate() const;
};

class FrontierDetector {
 public:
  FrontierDetector() = default;
  /// Throws ParameterError naming the field when `config` is invalid.
  explicit FrontierDetector(const FrontierConfig& config) : config_(config) { config_.validate(); }

  const FrontierConfig& config() const { return config_; }
  /// Replaces the configuration (validated first; ParameterError naming the field).
  void set_config(const FrontierConfig& config) {
    config.validate();
    config_ = config;
  }

  /// Frontier cells, 8-connected clusters and their geometry (map frame, metres), with no goal
  /// search; frontiers shorter than config.min_size_m are dropped. Reuses internal buffers.
  const std::vector<Frontier>& cluster(const OccupancyGrid& grid);

  /// Fills goal, goal_cell and path_distance_m of each frontier: the traversable cell that
  /// path_distances reaches nearest the frontier's anchor — its cell nearest the centroid — within
  /// config.goal_search_radius_m, failing that the nearest of the frontier's own cells. For a straight
  /// frontier the anchor is the centroid; for a curved one the centroid may lie far off the frontier
  /// (inside a wall, or at the robot for a ring around it), the anchor never does. Frontiers without
  /// such a cell keep an empty goal. A goal cell in the search radius must see the anchor (no
  /// lethal or unknown cell on the straight line between them): the nearest reachable cell can lie
  /// behind a wall, reachable only by a detour, from where the frontier is never seen.
  void assign_goals(std::vector<Frontier>& frontiers, const Costmap& costmap,
                    const PathDistanceField& path_distances) const;

  /// cluster() then path distances from robot (map frame) over costmap then assign_goals(). The
  /// costmap must share the grid's geometry. Unreachable frontiers are still returned.
  std::vector<Frontier> detect(const OccupancyGrid& grid, const Costmap& costmap, const Pose2& robot);

  /// The same for clusters found elsewhere (cluster() of the same grid, or an
  /// IncrementalFrontierDetector's frontiers()): path distances from robot over costmap, then
  /// assign_goals().
  std::vector<Frontier> detect(std::vector<Frontier> clusters, const Costmap& costmap, const Pose2& robot);

  /// The path distance field of the last detect() call.
  const PathDistanceField& path_distances() const { return path_distances_; }
  /// The frontier-cell mask of the last cluster()/detect() call, row-major: nonzero = frontier cell
  /// (clustering keeps its per-cell flags in these bytes instead of a second grid-sized buffer:
  /// visited, and near an occupied cell).
  const std::vector<std::uint8_t>& mask() const { return mask_; }

 private:
  FrontierConfig config_;
  std::vector<std::uint8_t> mask_;
  std::vector<Cell> cells_;  // the frontier cells, row-major
  std::vector<Cell> queue_;
  std::vector<Frontier> frontiers_;
  PathDistanceField path_distances_;
};

}  // namespace fhdrl
