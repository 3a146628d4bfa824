#pragma once
/// Geometry of a regular 2D grid in the map frame (ROS nav_msgs/MapMetaData semantics).
///
/// Cell (x, y) covers [origin + x*res, origin + (x+1)*res) and is stored at index y*width + x;
/// row 0 is the row at the origin (the bottom of a map_server image).
#include <fhdrl/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace fhdrl {

/// Integer cell coordinates: x is the column, y the row.
struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(Cell a, Cell b) { return a.x == b.x && a.y == b.y; }
  friend bool operator!=(Cell a, Cell b) { return !(a == b); }
};

/// A half-open rectangle of cells [x0, x1) x [y0, y1). Empty when x0 >= x1 or y0 >= y1.
struct CellRect {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;

  bool empty() const { return x0 >= x1 || y0 >= y1; }
  bool contains(Cell c) const { return c.x >= x0 && c.x < x1 && c.y >= y0 && c.y < y1; }
  /// The smallest rectangle holding both (an empty rectangle is the identity).
  CellRect united(const CellRect& o) const {
    if (empty()) return o;
    if (o.empty()) return *this;
    return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
  }
  /// Grows by n cells on every side.
  CellRect inflated(int n) const { return {x0 - n, y0 - n, x1 + n, y1 + n}; }
  /// Intersection with another rectangle.
  CellRect clipped(const CellRect& o) const {
    return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
  }
  friend bool operator==(const CellRect& a, const CellRect& b) {
    return a.x0 == b.x0 && a.y0 == b.y0 && a.x1 == b.x1 && a.y1 == b.y1;
  }
};

struct GridGeometry {
  int width = 0;            ///< cells
  int height = 0;           ///< cells
  double resolution = 0.05; ///< metres per cell
  Vec2 origin{0.0, 0.0};    ///< map-frame position of the outer corner of cell (0, 0), metres

  std::size_t size() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  CellRect bounds() const { return {0, 0, width, height}; }
  bool contains(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height; }
  /// Linear index of a cell (no bounds check).
  std::size_t index(Cell c) const { return static_cast<std::size_t>(c.y) * width + c.x; }
  /// Cell of a linear index.
  Cell cell(std::size_t i) const { return {static_cast<int>(i % width), static_cast<int>(i / width)}; }
  /// Cell holding a map-frame point, metres (may lie outside the grid).
  Cell cell_of(const Vec2& p) const {
    return {static_cast<int>(std::floor((p.x() - origin.x()) / resolution)),
            static_cast<int>(std::floor((p.y() - origin.y()) / resolution))};
  }
  /// Map-frame centre of a cell, metres.
  Vec2 center(Cell c) const {
    return {origin.x() + (c.x + 0.5) * resolution, origin.y() + (c.y + 0.5) * resolution};
  }
  /// Whether a map-frame point, metres, lies on the grid.
  bool contains(const Vec2& p) const { return contains(cell_of(p)); }
  /// Map-frame extent (max corner), metres.
  Vec2 max_corner() const { return origin + Vec2(width * resolution, height * resolution); }
  friend bool operator==(const GridGeometry& a, const GridGeometry& b) {
    return a.width == b.width && a.height == b.height && a.resolution == b.resolution && a.origin == b.origin;
  }
};

}  // namespace fhdrl
