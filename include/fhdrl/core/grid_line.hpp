#pragma once
/// The grid line walkers: which cells a ray or a segment crosses. Every module that walks cells
/// between two points (lidar casts, log-odds ray updates, path line-of-sight, goal visibility)
/// walks them with these, so they agree on which cells a line touches.
#include <fhdrl/core/grid_geometry.hpp>

#include <cmath>
#include <cstdlib>

namespace fhdrl {

/// Amanatides & Woo traversal: the state of a ray walking the grid cell by cell. `t_x` and `t_y`
/// are the ray parameters at which it crosses the next x and y cell boundary, `delta_x`/`delta_y`
/// the parameter one whole cell takes. advance() enters the next cell across the nearer boundary,
/// and in y when both are equally near (OctoMap's order). An axis the ray does not move along has
/// step 0 and a boundary "infinitely" far (kFar, finite so that the branch-free update never
/// multiplies infinity by zero).
struct GridRay {
  static constexpr double kFar = 1e300;

  Cell cell;          ///< the cell the ray is in
  int step_x = 0;     ///< -1, 0 or +1: the direction of x steps
  int step_y = 0;
  double t_x = kFar;  ///< parameter of the next x boundary
  double t_y = kFar;
  double delta_x = kFar;  ///< parameter per cell in x
  double delta_y = kFar;

  /// A ray in cell units: it starts at (px, py), where cell (i, j) spans [i, i+1) x [j, j+1), and
  /// moves (dx, dy) cells per unit of the parameter: unit (dx, dy) gives t in cells travelled;
  /// (dx, dy) = end - start gives t in [0, 1] along the segment.
  static GridRay in_cells(double px, double py, double dx, double dy) {
    GridRay r;
    const double fx = std::floor(px), fy = std::floor(py);
    r.cell = {static_cast<int>(fx), static_cast<int>(fy)};
    r.step_x = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : 0);
    r.step_y = dy > 0.0 ? 1 : (dy < 0.0 ? -1 : 0);
    if (r.step_x != 0) {
      r.delta_x = 1.0 / std::abs(dx);
      r.t_x = (r.step_x > 0 ? fx + 1.0 - px : px - fx) * r.delta_x;
    }
    if (r.step_y != 0) {
      r.delta_y = 1.0 / std::abs(dy);
      r.t_y = (r.step_y > 0 ? fy + 1.0 - py : py - fy) * r.delta_y;
    }
    return r;
  }

  /// A ray in metres on `geometry`: from `origin` (map frame) along the unit vector (dir_x, dir_y),
  /// starting in `start` (the cell of origin, or where a clipped ray enters the grid); t is in
  /// metres from `origin`, measured to the cell boundaries of `start` onwards.
  static GridRay in_metres(const GridGeometry& geometry, double origin_x, double origin_y, double dir_x,
                           double dir_y, Cell start) {
    GridRay r;
    const double res = geometry.resolution;
    r.cell = start;
    r.step_x = dir_x > 0.0 ? 1 : (dir_x < 0.0 ? -1 : 0);
    r.step_y = dir_y > 0.0 ? 1 : (dir_y < 0.0 ? -1 : 0);
    if (r.step_x != 0) {
      r.t_x = (geometry.origin.x() + (start.x + (r.step_x > 0 ? 1 : 0)) * res - origin_x) / dir_x;
      r.delta_x = res / std::abs(dir_x);
    }
    if (r.step_y != 0) {
      r.t_y = (geometry.origin.y() + (start.y + (r.step_y > 0 ? 1 : 0)) * res - origin_y) / dir_y;
      r.delta_y = res / std::abs(dir_y);
    }
    return r;
  }

  /// The parameter at which the ray leaves the current cell.
  double exit_t() const { return t_x < t_y ? t_x : t_y; }

  /// Enters the next cell. Returns 1 when it stepped in x, 0 when in y.
  ///
  /// Both next boundaries are summed before the comparison and one is selected after it. GCC makes
  /// the select a branch on the axis; where it predicts right the next step starts at once, which
  /// beat both the old branch-free update (an int-to-double conversion, a product and a sum on the
  /// loop's dependency chain: BM_MapUpdate/logodds 1.5x slower) and SSE2 compare masks (1.1x
  /// slower). The values are those of t += delta * (0 or 1): delta * 1 is delta, and the boundary
  /// that does not move keeps its value.
  int advance() {
    const bool along_x = t_x < t_y;
    const double next_x = t_x + delta_x, next_y = t_y + delta_y;
    t_x = along_x ? next_x : t_x;
    t_y = along_x ? t_y : next_y;
    cell.x += along_x ? step_x : 0;
    cell.y += along_x ? 0 : step_y;
    return along_x ? 1 : 0;
  }

  /// Enters the diagonal cell at once, for a crossing exactly through a cell corner.
  void advance_both() {
    cell.x += step_x;
    cell.y += step_y;
    t_x += delta_x;
    t_y += delta_y;
  }
};

/// Visits every cell the segment from (ax, ay) to (bx, by) touches, in cell units (cell (i, j) spans
/// [i, i+1) x [j, j+1)), from the first cell to the last: a supercover, so where the segment passes
/// exactly through a cell corner (within 1e-9) both side cells are visited before the diagonal one.
/// `visit(cell)` returns false to stop; returns false when visit stopped the walk.
template <typename Visit>
bool walk_supercover(double ax, double ay, double bx, double by, Visit&& visit) {
  GridRay ray = GridRay::in_cells(ax, ay, bx - ax, by - ay);
  const Cell end{static_cast<int>(std::floor(bx)), static_cast<int>(std::floor(by))};
  if (!visit(ray.cell)) return false;
  constexpr double kCornerEps = 1e-9;
  int steps_left = std::abs(end.x - ray.cell.x) + std::abs(end.y - ray.cell.y);
  while (steps_left > 0) {
    if (std::abs(ray.t_x - ray.t_y) < kCornerEps) {
      const Cell c = ray.cell;
      if (!visit(Cell{c.x + ray.step_x, c.y}) || !visit(Cell{c.x, c.y + ray.step_y})) return false;
      ray.advance_both();
      steps_left -= 2;
    } else {
      ray.advance();
      --steps_left;
    }
    if (!visit(ray.cell)) return false;
  }
  return true;
}

/// Visits the cells of the 8-connected Bresenham line from a to b, both included, in order;
/// `visit(cell)` returns false to stop. Returns false when visit stopped the walk.
template <typename Visit>
bool walk_bresenham(Cell a, Cell b, Visit&& visit) {
  const int dx = std::abs(b.x - a.x), dy = -std::abs(b.y - a.y);
  const int sx = a.x < b.x ? 1 : -1, sy = a.y < b.y ? 1 : -1;
  int err = dx + dy;
  Cell c = a;
  for (;;) {
    if (!visit(c)) return false;
    if (c == b) return true;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      c.x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      c.y += sy;
    }
  }
}

}  // namespace fhdrl
