#include <fhdrl/scoring/occupancy_score.hpp>

#include <algorithm>
#include <cmath>

namespace fhdrl {
namespace {

// Sums weight(v) over the cells whose centre lies within r of centre (metres), restricted to the
// cells with x >= min_cell.x and y >= min_cell.y.
template <typename Weight>
double disc_sum(const Costmap& costmap, const Vec2& centre, double r, Cell min_cell, Weight weight) {
  const GridGeometry& g = costmap.geometry;
  const int n = static_cast<int>(std::ceil(r / g.resolution)) + 1;
  const Cell c0 = g.cell_of(centre);
  const int x0 = std::max({c0.x - n, min_cell.x, 0});
  const int y0 = std::max({c0.y - n, min_cell.y, 0});
  const int x1 = std::min(c0.x + n, g.width - 1);
  const int y1 = std::min(c0.y + n, g.height - 1);
  const double r2 = r * r * (1.0 + 1e-12);  // cells exactly on the circle count, despite rounding
  double sum = 0.0;
  for (int y = y0; y <= y1; ++y) {
    const std::uint8_t* row = costmap.data.data() + static_cast<std::size_t>(y) * g.width;
    for (int x = x0; x <= x1; ++x) {
      if ((g.center({x, y}) - centre).squaredNorm() <= r2) sum += weight(row[x]);
    }
  }
  return sum;
}

}  // namespace

double occupancy_score(const Frontier& frontier, const Costmap& costmap) {
  const double res = costmap.geometry.resolution;
  const double r = std::max(frontier.radius_m, res);
  const double sum = disc_sum(costmap, frontier.centroid, r, Cell{0, 0}, occupancy_weight);
  const double area_cells = M_PI * (r / res) * (r / res);
  const double average = std::min(1.0, sum / area_cells);
  return average / std::cosh(frontier.length_m);
}

double occupancy_term_as_coded(const Frontier& frontier, const Costmap& costmap) {
  const double res = costmap.geometry.resolution;
  const double r = std::max(frontier.radius_m, res);
  const Cell c0 = costmap.geometry.cell_of(frontier.centroid);
  const double sum =
      disc_sum(costmap, frontier.centroid, r, c0, [](std::uint8_t v) { return (v + 1.0) / 25.5; });
  return sum / (M_PI * (r / res) * (r / res));
}

}  // namespace fhdrl
