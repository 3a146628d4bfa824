#pragma once
/// Shortest path lengths from the robot over traversable costmap cells (8-connected Dijkstra).
#include <fhdrl/core/costmap.hpp>
#include <fhdrl/core/types.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace fhdrl {

class PathDistanceField {
 public:
  static constexpr double kUnreachable = std::numeric_limits<double>::infinity();

  /// Recomputes distances (metres) from the cell holding start (map frame, metres) over cells with
  /// Costmap::traversable. Steps cost resolution (4-neighbours) or √2·resolution (diagonals); a
  /// diagonal step is taken only when both cells it cuts past are traversable, so paths never
  /// squeeze through a wall corner. When the start cell itself is not traversable (the robot sits in
  /// an inscribed cell after a near miss), the search starts instead from the nearest traversable
  /// cell within start_search_radius_m, seeded with its straight-line distance. Returns the cell the
  /// search started from, or nullopt when none exists (then every distance is unreachable).
  /// Buffers are kept between calls; no allocation once sized for the costmap.
  std::optional<Cell> compute(const Costmap& costmap, const Vec2& start, double start_search_radius_m = 0.5);

  /// A field bounded to what the caller needs: as compute() from `start` (map frame), but the search
  /// stops as soon as every cell of `targets` is settled. at() is then exact for the targets (+inf
  /// for those unreachable) and for every cell nearer than the farthest of them; cells beyond read
  /// +inf or an upper bound. The cost grows with the area within the farthest target's distance,
  /// not with the map.
  std::optional<Cell> compute_until(const Costmap& costmap, const Vec2& start, const std::vector<Cell>& targets,
                                    double start_search_radius_m = 0.5);

  /// Path distance to a cell, metres; +inf when unreachable or off the grid.
  double at(Cell c) const {
    if (!geometry_.contains(c)) return kUnreachable;
    return dist_[geometry_.index(c)];
  }
  /// Geometry of the last computed field (cells, metres).
  const GridGeometry& geometry() const { return geometry_; }

 private:
  std::optional<Cell> search(const Costmap& costmap, const Vec2& start, double start_search_radius_m,
                             const std::vector<Cell>* targets);

  GridGeometry geometry_;
  std::vector<double> dist_;
  std::vector<std::pair<double, std::uint32_t>> heap_;
  std::vector<std::uint32_t> pending_;  ///< target indices not yet settled (compute_until)
};

}  // namespace fhdrl
