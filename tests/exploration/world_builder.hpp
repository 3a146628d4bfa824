#pragma once
// Small worlds for exploration tests, drawn in metres: a walled room plus wall rectangles.
#include <fhdrl/core/occupancy_grid.hpp>

#include <cmath>
#include <initializer_list>

namespace fhdrl::test {

struct Rect {
  double x0, y0, x1, y1;  // metres, map frame
};

/// A width x height metre world, free inside, `wall` metres of wall all round (when wall > 0),
/// plus the given solid rectangles.
inline OccupancyGrid make_world(double width, double height, std::initializer_list<Rect> walls, double wall = 0.15,
                                double resolution = 0.05) {
  GridGeometry g{static_cast<int>(std::lround(width / resolution)), static_cast<int>(std::lround(height / resolution)),
                 resolution, {0.0, 0.0}};
  OccupancyGrid grid(g, OccupancyGrid::kFree);
  auto fill = [&](const Rect& r) {
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const Vec2 c = g.center({x, y});
        if (c.x() >= r.x0 && c.x() <= r.x1 && c.y() >= r.y0 && c.y() <= r.y1) grid.at({x, y}) = OccupancyGrid::kOccupied;
      }
  };
  if (wall > 0) {
    fill({0, 0, width, wall});
    fill({0, height - wall, width, height});
    fill({0, 0, wall, height});
    fill({width - wall, 0, width, height});
  }
  for (const Rect& r : walls) fill(r);
  return grid;
}

}  // namespace fhdrl::test
