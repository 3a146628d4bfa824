#pragma once
/// Path utilities for the global plan: length, line-of-sight simplification, resampling,
/// replanning checks and the look-ahead ("carrot") point a path follower steers at.
#include <fhdrl/core/costmap.hpp>
#include <fhdrl/core/grid_geometry.hpp>
#include <fhdrl/core/types.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace fhdrl {

/// Polyline length, metres (0 for fewer than two points).
double path_length(const Path& path);

/// Whether the straight segment a->b (map frame, metres) only crosses on-grid cells with cost < cost_limit.
/// Every cell the segment touches is checked (supercover), so a diagonal never slips between two blocked cells.
bool segment_clear(const Costmap& costmap, const Vec2& a, const Vec2& b, int cost_limit = Costmap::kInscribed);

/// Line-of-sight shortcutting, map frame metres: keeps the first and last points and drops an
/// intermediate point whenever the straight segment from the last kept point stays clear (cost < cost_limit).
/// A limit below 253 keeps shortcuts out of the inflated band that a cost-aware plan avoided.
Path simplify_path(const Path& path, const Costmap& costmap, int cost_limit = Costmap::kInscribed);

/// Points every `spacing` metres of arc length along the path, keeping both ends (spacing > 0).
Path resample_path(const Path& path, double spacing);

/// Whether any of cells[from..] is off the grid, inscribed (253) or lethal (254): time to replan.
/// Unknown cells do not block (a plan with allow_unknown may cross them).
bool path_blocked(const std::vector<Cell>& cells, const Costmap& costmap, std::size_t from = 0);

/// Index of the path vertex nearest to p (metres), searching vertices [from, from + window).
/// Searching forward from the last match keeps progress monotone on paths that loop back.
std::size_t nearest_path_index(const Path& path, const Vec2& p, std::size_t from = 0,
                               std::size_t window = std::numeric_limits<std::size_t>::max());

/// The closest point of a path to a query point, metres.
struct PathProjection {
  std::size_t segment = 0;  ///< the point lies on segment [segment, segment + 1]
  double t = 0.0;           ///< fraction along that segment, 0..1
  Vec2 point{0.0, 0.0};     ///< map frame, metres
  double distance = 0.0;    ///< from the query point, metres
};

/// Projects p onto the segments starting at vertex `from` (map frame, metres). Path must be non-empty.
PathProjection project_onto_path(const Path& path, const Vec2& p, std::size_t from = 0,
                                 std::size_t window = std::numeric_limits<std::size_t>::max());

struct CarrotPoint {
  Vec2 point{0.0, 0.0};     ///< map frame, metres
  std::size_t segment = 0;  ///< segment holding the point
  bool at_end = false;      ///< the path ended before the look-ahead distance
};

/// The point `lookahead` metres of arc length further along the path than the robot's projection
/// onto it (searched over segments [from, from + window)), map frame; the last point when the path is shorter.
CarrotPoint carrot_point(const Path& path, const Vec2& robot, double lookahead, std::size_t from = 0,
                         std::size_t window = std::numeric_limits<std::size_t>::max());

/// Arc length from the robot's projection onto the path (segments [from, from + window)) to its end, metres.
double remaining_length(const Path& path, const Vec2& robot, std::size_t from = 0,
                        std::size_t window = std::numeric_limits<std::size_t>::max());

}  // namespace fhdrl
