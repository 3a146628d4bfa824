#include <fhdrl/core/error.hpp>
#include <fhdrl/core/occupancy_grid.hpp>

#include <sstream>

namespace fhdrl {

void require(bool ok, const std::string& field, const std::string& expected, double value) {
  if (ok) return;
  std::ostringstream os;
  os << "must be " << expected << ", got " << value;
  throw ParameterError(field, os.str());
}

CellCounts count_cells(const OccupancyGrid& grid) {
  CellCounts counts;
  for (std::int8_t v : grid.data) {
    switch (OccupancyGrid::classify(v)) {
      case CellState::Free: ++counts.free; break;
      case CellState::Occupied: ++counts.occupied; break;
      case CellState::Unknown: ++counts.unknown; break;
    }
  }
  return counts;
}

}  // namespace fhdrl
