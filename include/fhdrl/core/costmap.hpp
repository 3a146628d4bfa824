#pragma once
/// A 2D costmap with Nav2 costmap_2d values: 0 free, 1..252 inflated, 253 inscribed, 254 lethal, 255 unknown.
#include <fhdrl/core/grid_geometry.hpp>

#include <cstdint>
#include <vector>

namespace fhdrl {

struct Costmap {
  static constexpr std::uint8_t kFreeSpace = 0;
  /// The highest inflated cost: a cell near, but not within, the inscribed radius of an obstacle.
  static constexpr std::uint8_t kMaxInflated = 252;
  static constexpr std::uint8_t kInscribed = 253;
  static constexpr std::uint8_t kLethal = 254;
  static constexpr std::uint8_t kNoInformation = 255;

  GridGeometry geometry;
  std::vector<std::uint8_t> data;  ///< row-major, index = y*width + x

  Costmap() = default;
  explicit Costmap(const GridGeometry& g, std::uint8_t fill = kNoInformation) : geometry(g), data(g.size(), fill) {}

  std::uint8_t at(Cell c) const { return data[geometry.index(c)]; }
  std::uint8_t& at(Cell c) { return data[geometry.index(c)]; }
  /// True for cells the robot centre may occupy: known and below the inscribed cost.
  static bool traversable(std::uint8_t v) { return v < kInscribed; }
};

}  // namespace fhdrl
