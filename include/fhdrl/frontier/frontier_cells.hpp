#pragma once
/// Frontier-cell detection (the paper's Algorithm 1): a FREE cell with at least one UNKNOWN
/// 4-neighbour is a frontier cell.
///
/// The paper's pseudo-code tests the left neighbour for "obstacle" (ς_o) and the other three for
/// "unknown" (ς_u); that is read here as a typo and all four neighbours are tested for unknown,
/// which is what the surrounding text and every frontier explorer do. Cells outside the grid count
/// as not unknown, so the map edge never creates frontiers (a known failure mode of explore_lite).
/// Free/unknown follow OccupancyGrid::classify (unknown < 0, free 0..64, occupied >= 65).
#include <fhdrl/core/occupancy_grid.hpp>

#include <cstdint>
#include <vector>

namespace fhdrl {

/// Writes 1 (frontier) or 0 into mask for every cell of region ∩ grid (cells, row-major index
/// y*width + x) and leaves every other entry alone. mask must hold grid.geometry.size() bytes.
/// After the map changes inside a rectangle R, rescanning R.inflated(1) restores the full-scan mask.
void detect_frontier_cells(const OccupancyGrid& grid, const CellRect& region, std::vector<std::uint8_t>& mask);

/// Full-grid scan; resizes mask to grid.geometry.size() (no allocation when it already has that size).
void detect_frontier_cells(const OccupancyGrid& grid, std::vector<std::uint8_t>& mask);

/// The region scan, also appending the region's frontier cells to cells in row-major order.
void detect_frontier_cells(const OccupancyGrid& grid, const CellRect& region, std::vector<std::uint8_t>& mask,
                           std::vector<Cell>& cells);

}  // namespace fhdrl
