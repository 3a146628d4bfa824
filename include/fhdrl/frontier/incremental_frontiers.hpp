#pragma once
/// Frontier clusters kept up to date from the cells a map update changed, instead of a detection
/// over the whole grid after every scan.
///
/// After every update() the frontiers are those FrontierDetector::cluster() finds on the same grid
/// with the same config: the same clusters, their cells in the same order, the same geometry, and
/// the clusters in the same order (by their first cell in row-major order). An update costs in
/// proportion to the changed rectangle and the clusters within two cells of it, not to the grid.
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/frontier/frontier.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

namespace fhdrl {

class IncrementalFrontierDetector {
 public:
  IncrementalFrontierDetector() = default;
  /// Throws ParameterError naming the field when `config` is invalid.
  explicit IncrementalFrontierDetector(const FrontierConfig& config) : config_(config) { config_.validate(); }

  const FrontierConfig& config() const { return config_; }

  /// Detects every frontier of grid from scratch.
  void reset(const OccupancyGrid& grid);
  /// Brings the frontiers up to date after the cells inside `changed` (cells, e.g.
  /// Mapper::last_changed()) changed value; every cell outside it must hold the value it had at the
  /// last reset() or update(). The first call, and a call with a grid of another geometry, is a
  /// reset(). An empty rectangle changes nothing.
  void update(const OccupancyGrid& grid, const CellRect& changed);

  /// The frontiers, in FrontierDetector::cluster()'s order (copies).
  std::vector<Frontier> frontiers() const;
  /// How many frontiers there are (clusters the config drops are not counted).
  std::size_t size() const;

 private:
  struct Cluster {
    std::size_t first = 0;             // row-major index of its first cell: its place in order_
    std::vector<Cell> cells;           // in search order from that cell
    std::optional<Frontier> frontier;  // empty when config_ drops the cluster
  };

  void grow(const OccupancyGrid& grid, std::size_t first);

  FrontierConfig config_;
  GridGeometry geometry_;
  std::vector<std::uint8_t> mask_;    // bit 0: frontier cell; frontier_detail::kNearWallFlag
  std::vector<std::uint32_t> label_;  // 1 + the cluster's slot, 0 for none
  std::vector<Cluster> slots_;
  std::vector<std::uint32_t> free_slots_;
  std::map<std::size_t, std::uint32_t> order_;  // first cell -> slot
  // Scratch, kept to avoid allocating per update.
  std::vector<Cell> cells_;
  std::vector<std::size_t> seeds_;
  std::vector<std::uint32_t> affected_;
};

}  // namespace fhdrl
