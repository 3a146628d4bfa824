#pragma once
// What FrontierDetector and IncrementalFrontierDetector share: which 8-connected clusters of
// frontier cells are frontiers, and their geometry, so that both give the same frontiers.
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/frontier/frontier.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>

#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

namespace fhdrl::frontier_detail {

/// Flag bit set in a frontier-cell mask byte when the cell has an occupied cell at most two cells
/// away (FrontierConfig::max_wall_contact_fraction). The low two bits stay free for the mask's own
/// values (1 a frontier cell, 2 one a search has visited).
constexpr std::uint8_t kNearWallFlag = 4;

// SWAR over 8 grid bytes (little-endian: byte k is the cell k columns right of the first). A byte
// is occupied when it is non-negative and at least kOccupiedThreshold: top bit clear and
// (b & 0x7F) + (128 - 65) carrying into the top bit, which cannot spill into the next byte.
inline std::uint64_t occupied_bytes(const std::int8_t* p) {
  constexpr std::uint64_t kHigh = 0x8080808080808080ULL;
  constexpr std::uint64_t kLow7 = 0x7F7F7F7F7F7F7F7FULL;
  constexpr std::uint64_t kOccupiedBias =
      0x0101010101010101ULL * static_cast<std::uint64_t>(128 - OccupancyGrid::kOccupiedThreshold);
  std::uint64_t w;
  std::memcpy(&w, p, sizeof w);
  return ((w & kLow7) + kOccupiedBias) & ~w & kHigh;
}

/// Whether an occupied cell lies in the 5 x 5 block centred on c (cells off the grid are not).
/// Inline: it runs once per frontier cell.
inline bool occupied_within_two(const OccupancyGrid& grid, Cell c) {
  const GridGeometry& g = grid.geometry;
  if (c.x >= 2 && c.x + 6 <= g.width && c.y >= 2 && c.y + 2 < g.height) {
    // The 5 x 5 block as five 5-byte row windows; the 8-byte loads stay inside the grid because
    // x + 5 < width.
    constexpr std::uint64_t kFiveBytes = 0x000000FFFFFFFFFFULL;
    const std::ptrdiff_t w = g.width;
    const std::int8_t* p = grid.data.data() + (c.y - 2) * w + (c.x - 2);
    const std::uint64_t any = occupied_bytes(p) | occupied_bytes(p + w) | occupied_bytes(p + 2 * w) |
                              occupied_bytes(p + 3 * w) | occupied_bytes(p + 4 * w);
    return (any & kFiveBytes) != 0;
  }
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const Cell n{c.x + dx, c.y + dy};
      if (g.contains(n) && grid.is_occupied(n)) return true;
    }
  return false;
}

/// detect_frontier_cells() over the whole grid, listing the frontier cells in row-major order in
/// cells, and with flag_near_walls setting kNearWallFlag in the mask where occupied_within_two().
void detect_flagged_frontier_cells(const OccupancyGrid& grid, std::vector<std::uint8_t>& mask, std::vector<Cell>& cells,
                                   bool flag_near_walls);

/// The frontier a cluster makes, or nullopt when config drops it (length, passage, wall interior).
/// cells in search order, sum_x / sum_y the sums of their coordinates; flags[index] carries
/// kNearWallFlag for every cell of the cluster near an occupied cell (read only when
/// config.max_wall_contact_fraction < 1).
std::optional<Frontier> make_frontier(const OccupancyGrid& grid, const std::vector<Cell>& cells, long sum_x,
                                      long sum_y, const std::uint8_t* flags, const FrontierConfig& config);

}  // namespace fhdrl::frontier_detail
