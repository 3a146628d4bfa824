#pragma once
/// Hand-drawn ASCII maps for tests and examples: '.' free, '#' occupied, '?' unknown.
/// The first text line is the top row (largest y), as a map image is drawn.
#include <fhdrl/core/occupancy_grid.hpp>

#include <string>

namespace fhdrl {

/// Builds a grid from rows of text; other characters throw ParameterError naming row and column.
OccupancyGrid grid_from_ascii(const std::string& text, double resolution = 0.05, Vec2 origin = {0.0, 0.0});
/// The inverse of grid_from_ascii (intermediate values print as '#' when occupied, '.' when free).
std::string grid_to_ascii(const OccupancyGrid& grid);

}  // namespace fhdrl
