#pragma once
// What FrontierDetector and IncrementalFrontierDetector share: which 8-connected clusters of
// frontier cells are frontiers, and their geometry, so that both give the same frontiers.
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/frontier/frontier.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace fhdrl::frontier_detail {

/// Flag bit set in a frontier-cell mask byte when the cell has an occupied cell at most two cells
/// away (FrontierConfig::max_wall_contact_fraction). The low two bits stay free for the mask's own
/// values (1 a frontier cell, 2 one a search has visited).
constexpr std::uint8_t kNearWallFlag = 4;

/// Whether an occupied cell lies in the 5 x 5 block centred on c (cells off the grid are not).
bool occupied_within_two(const OccupancyGrid& grid, Cell c);

/// The frontier a cluster makes, or nullopt when config drops it (length, passage, wall interior).
/// cells in search order, sum_x / sum_y the sums of their coordinates; flags[index] carries
/// kNearWallFlag for every cell of the cluster near an occupied cell (read only when
/// config.max_wall_contact_fraction < 1).
std::optional<Frontier> make_frontier(const OccupancyGrid& grid, const std::vector<Cell>& cells, long sum_x,
                                      long sum_y, const std::uint8_t* flags, const FrontierConfig& config);

}  // namespace fhdrl::frontier_detail
