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
    const std::size_t i = padded(c);
    return state_[i] >= kLabelled ? dist_[i] : kUnreachable;
  }
  /// Geometry of the last computed field (cells, metres).
  const GridGeometry& geometry() const { return geometry_; }

 private:
  static constexpr std::size_t kBuckets = 4;  ///< a step spans at most two buckets (sqrt 2 < 2), plus the current
  static constexpr std::uint8_t kBlocked = 0, kOpen = 1, kLabelled = 2, kExpanded = 3;

  std::size_t padded(Cell c) const { return (static_cast<std::size_t>(c.y) + 1) * padded_width_ + c.x + 1; }
  std::optional<Cell> prepare(const Costmap& costmap, const Vec2& start, double start_search_radius_m,
                              double& seed_dist);
  void mark_traversable(const Costmap& costmap);
  void settle_by_buckets(std::size_t seed, double seed_dist, std::vector<std::size_t>* pending);
  bool all_settled(std::vector<std::size_t>& pending, std::size_t done_bucket) const;

  GridGeometry geometry_;
  // Both grids have a one-cell blocked border (padded_width_ = width + 2). A distance is valid only
  // where the state is kLabelled or kExpanded, so a new field never clears the old distances.
  std::size_t padded_width_ = 2;
  std::vector<std::uint8_t> state_;
  std::vector<double> dist_;
  std::vector<std::uint32_t> buckets_[kBuckets];  ///< cell indices by floor(distance / resolution), a ring
  std::vector<std::size_t> pending_;              ///< target indices not yet settled (compute_until)
};

}  // namespace fhdrl
