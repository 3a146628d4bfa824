#include <fhdrl/sim/static_geometry.hpp>

namespace fhdrl {

std::vector<CellRect> merge_solid_cells(const OccupancyGrid& grid, bool unknown_as_solid) {
  std::vector<CellRect> done;
  // Rectangles still growing downwards through the rows; their x ranges are sorted and disjoint,
  // as are the current row's runs, so one merge pass per row matches equal runs.
  std::vector<CellRect> open, next_open;
  std::vector<std::pair<int, int>> runs;
  for (int y = 0; y < grid.height(); ++y) {
    runs.clear();
    for (int x = 0; x < grid.width();) {
      if (!is_solid_cell(grid, {x, y}, unknown_as_solid)) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < grid.width() && is_solid_cell(grid, {x, y}, unknown_as_solid)) ++x;
      runs.emplace_back(x0, x);
    }
    next_open.clear();
    std::size_t i = 0;
    for (const auto& [x0, x1] : runs) {
      while (i < open.size() && open[i].x0 < x0) done.push_back(open[i++]);
      if (i < open.size() && open[i].x0 == x0 && open[i].x1 == x1) {
        CellRect r = open[i++];
        r.y1 = y + 1;
        next_open.push_back(r);
      } else {
        next_open.push_back({x0, y, x1, y + 1});
      }
    }
    while (i < open.size()) done.push_back(open[i++]);
    open.swap(next_open);
  }
  done.insert(done.end(), open.begin(), open.end());
  return done;
}

std::vector<CellRect> boundary_rects(const GridGeometry& g, int thickness) {
  const int t = thickness;
  return {{-t, -t, g.width + t, 0},
          {-t, g.height, g.width + t, g.height + t},
          {-t, 0, 0, g.height},
          {g.width, 0, g.width + t, g.height}};
}

std::size_t count_solid_cells(const OccupancyGrid& grid, bool unknown_as_solid) {
  std::size_t n = 0;
  for (std::int8_t v : grid.data) {
    const CellState s = OccupancyGrid::classify(v);
    n += s == CellState::Occupied || (unknown_as_solid && s == CellState::Unknown);
  }
  return n;
}

}  // namespace fhdrl
