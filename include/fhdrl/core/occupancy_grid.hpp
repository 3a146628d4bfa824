#pragma once
/// An occupancy grid with ROS nav_msgs/OccupancyGrid int8 semantics: -1 unknown, 0..100 occupancy %.
#include <fhdrl/core/grid_geometry.hpp>

#include <cstdint>
#include <vector>

namespace fhdrl {

enum class CellState : std::uint8_t { Free, Occupied, Unknown };

struct OccupancyGrid {
  static constexpr std::int8_t kUnknown = -1;
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kOccupied = 100;
  /// Values at or above this are obstacles (Nav2 static layer's lethal_threshold default is 100;
  /// we use map_server's occupied_thresh 0.65 so scale-mode maps classify as map_server does).
  static constexpr std::int8_t kOccupiedThreshold = 65;

  GridGeometry geometry;
  std::vector<std::int8_t> data;  ///< row-major, index = y*width + x

  OccupancyGrid() = default;
  /// A grid of the given geometry filled with one value.
  explicit OccupancyGrid(const GridGeometry& g, std::int8_t fill = kUnknown) : geometry(g), data(g.size(), fill) {}

  static CellState classify(std::int8_t v) {
    if (v < 0) return CellState::Unknown;
    return v >= kOccupiedThreshold ? CellState::Occupied : CellState::Free;
  }
  CellState state(Cell c) const { return classify(data[geometry.index(c)]); }
  std::int8_t at(Cell c) const { return data[geometry.index(c)]; }
  std::int8_t& at(Cell c) { return data[geometry.index(c)]; }
  bool is_free(Cell c) const { return state(c) == CellState::Free; }
  bool is_occupied(Cell c) const { return state(c) == CellState::Occupied; }
  bool is_unknown(Cell c) const { return state(c) == CellState::Unknown; }
  int width() const { return geometry.width; }
  int height() const { return geometry.height; }
};

/// Counts of cells per state.
struct CellCounts {
  std::size_t free = 0;
  std::size_t occupied = 0;
  std::size_t unknown = 0;
};
CellCounts count_cells(const OccupancyGrid& grid);

}  // namespace fhdrl
