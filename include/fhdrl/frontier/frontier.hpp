#pragma once
/// One frontier: an 8-connected cluster of frontier cells and its geometry in the map frame.
#include <fhdrl/core/grid_geometry.hpp>
#include <fhdrl/core/types.hpp>

#include <limits>
#include <optional>
#include <vector>

namespace fhdrl {

struct Frontier {
  std::vector<Cell> cells;        ///< the frontier cells, grid cells
  Vec2 centroid{0.0, 0.0};        ///< mean of the cell centres, map frame, metres
  Vec2 farthest{0.0, 0.0};        ///< centre of the cell farthest from the centroid, map frame, metres
  double radius_m = 0.0;          ///< |farthest - centroid|, metres
  /// Frontier length a_f, metres: cells x resolution. A diagonal run is counted per cell, not by
  /// its Euclidean length, which is what explore_lite's min_frontier_size compares against.
  double length_m = 0.0;
  std::optional<Vec2> goal;       ///< reachable goal point (cell centre), map frame; empty = unreachable
  std::optional<Cell> goal_cell;  ///< the cell of goal
  double path_distance_m = std::numeric_limits<double>::infinity();  ///< robot -> goal over traversable cells, metres

  /// Whether a goal exists and a path to it does.
  bool reachable() const { return goal.has_value() && path_distance_m < std::numeric_limits<double>::infinity(); }
};

}  // namespace fhdrl
