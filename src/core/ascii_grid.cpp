#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/error.hpp>

#include <sstream>
#include <vector>

namespace fhdrl {

OccupancyGrid grid_from_ascii(const std::string& text, double resolution, Vec2 origin) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    // Leading indentation lets tests write maps inside raw string literals.
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    rows.push_back(line.substr(first));
  }
  if (rows.empty()) throw ParameterError("ascii map", "has no rows");
  const int width = static_cast<int>(rows.front().size());
  GridGeometry g{width, static_cast<int>(rows.size()), resolution, origin};
  OccupancyGrid grid(g);
  for (int r = 0; r < g.height; ++r) {
    if (static_cast<int>(rows[r].size()) != width)
      throw ParameterError("ascii map row " + std::to_string(r), "has " + std::to_string(rows[r].size()) +
                                                                     " columns, expected " + std::to_string(width));
    const int y = g.height - 1 - r;
    for (int x = 0; x < width; ++x) {
      std::int8_t v;
      switch (rows[r][x]) {
        case '.': v = OccupancyGrid::kFree; break;
        case '#': v = OccupancyGrid::kOccupied; break;
        case '?': v = OccupancyGrid::kUnknown; break;
        default:
          throw ParameterError("ascii map row " + std::to_string(r) + " column " + std::to_string(x),
                               std::string("unexpected character '") + rows[r][x] + "', expected . # or ?");
      }
      grid.at({x, y}) = v;
    }
  }
  return grid;
}

std::string grid_to_ascii(const OccupancyGrid& grid) {
  std::string out;
  for (int y = grid.height() - 1; y >= 0; --y) {
    for (int x = 0; x < grid.width(); ++x) {
      switch (grid.state({x, y})) {
        case CellState::Free: out += '.'; break;
        case CellState::Occupied: out += '#'; break;
        case CellState::Unknown: out += '?'; break;
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace fhdrl
