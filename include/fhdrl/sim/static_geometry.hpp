#pragma once
/// The static world as few axis-aligned cell rectangles (one Box2D box fixture each).
#include <fhdrl/core/grid_geometry.hpp>
#include <fhdrl/core/occupancy_grid.hpp>

#include <cstddef>
#include <vector>

namespace fhdrl {

/// Whether a cell blocks robot and lidar: occupied, or unknown when unknown_as_solid.
inline bool is_solid_cell(const OccupancyGrid& grid, Cell c, bool unknown_as_solid) {
  const CellState s = grid.state(c);
  return s == CellState::Occupied || (unknown_as_solid && s == CellState::Unknown);
}

/// Solid cells of the grid merged greedily into disjoint rectangles, cells: runs along each row,
/// then runs with the same columns in consecutive rows merged into one rectangle. Their union is
/// exactly the solid cells.
std::vector<CellRect> merge_solid_cells(const OccupancyGrid& grid, bool unknown_as_solid);

/// Four rectangles, cells, of the given thickness enclosing the grid bounds from outside
/// (they overlap nothing inside the grid).
std::vector<CellRect> boundary_rects(const GridGeometry& geometry, int thickness);

/// Number of solid cells, cells.
std::size_t count_solid_cells(const OccupancyGrid& grid, bool unknown_as_solid);

}  // namespace fhdrl
