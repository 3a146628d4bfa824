#include <fhdrl/frontier/incremental_frontiers.hpp>

#include <fhdrl/frontier/frontier_cells.hpp>

#include "frontier/cluster_filters.hpp"

#include <algorithm>
#include <cstring>

namespace fhdrl {

using frontier_detail::kNearWallFlag;

void IncrementalFrontierDetector::reset(const OccupancyGrid& grid) {
  geometry_ = grid.geometry;
  const std::size_t n = geometry_.size();
  label_.assign(n, 0);
  slots_.clear();
  free_slots_.clear();
  order_.clear();
  frontier_detail::detect_flagged_frontier_cells(grid, mask_, cells_, config_.max_wall_contact_fraction < 1.0);
  for (const Cell& c : cells_) {
    const std::size_t i = geometry_.index(c);
    if (label_[i] == 0) grow(grid, i);
  }
}

// A breadth-first search from `first` over unlabelled frontier cells, 8-neighbours visited rows
// bottom to top and columns left to right: FrontierDetector::cluster()'s search, so the cells come
// in the same order when `first` is the cluster's first cell in row-major order.
void IncrementalFrontierDetector::grow(const OccupancyGrid& grid, std::size_t first) {
  std::uint32_t slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    slot = static_cast<std::uint32_t>(slots_.size());
    slots_.emplace_back();
  }
  Cluster& cluster = slots_[slot];
  cluster.first = first;
  std::vector<Cell>& cells = cluster.cells;
  cells.clear();
  const std::uint32_t label = slot + 1;
  const int w = geometry_.width, h = geometry_.height;
  cells.push_back(geometry_.cell(first));
  label_[first] = label;
  long sum_x = 0, sum_y = 0;
  for (std::size_t head = 0; head < cells.size(); ++head) {
    const Cell c = cells[head];
    sum_x += c.x;
    sum_y += c.y;
    const int ya = std::max(c.y - 1, 0), yb = std::min(c.y + 1, h - 1);
    const int xa = std::max(c.x - 1, 0), xb = std::min(c.x + 1, w - 1);
    for (int ny = ya; ny <= yb; ++ny) {
      const std::size_t row = static_cast<std::size_t>(ny) * static_cast<std::size_t>(w);
      for (int nx = xa; nx <= xb; ++nx) {
        const std::size_t j = row + static_cast<std::size_t>(nx);
        if ((mask_[j] & 1) != 0 && label_[j] == 0) {
          label_[j] = label;
          cells.push_back({nx, ny});
        }
      }
    }
  }
  cluster.frontier = frontier_detail::make_frontier(grid, cells, sum_x, sum_y, mask_.data(), config_);
  order_.emplace(first, slot);
}

void IncrementalFrontierDetector::update(const OccupancyGrid& grid, const CellRect& changed) {
  if (mask_.empty() || !(grid.geometry == geometry_)) {
    reset(grid);
    return;
  }
  const CellRect bounds = geometry_.bounds();
  if (changed.clipped(bounds).empty()) return;
  // Cells change only in `changed`; so frontier cells only within one cell of it, the wall flags
  // within two, and a cluster can gain, lose or join cells, or change its flags, only if it has a
  // cell within two cells of it. Every other cluster stays as it is.
  const CellRect rescan = changed.inflated(1).clipped(bounds);
  const CellRect reach = changed.inflated(2).clipped(bounds);
  affected_.clear();
  const std::size_t width = static_cast<std::size_t>(geometry_.width);
  for (int y = reach.y0; y < reach.y1; ++y) {
    // Only frontier cells carry labels: the mask's bytes are tested 8 at a time, and the 4-byte
    // labels read only where one is set.
    const std::size_t row = static_cast<std::size_t>(y) * width;
    for (std::size_t i = row + static_cast<std::size_t>(reach.x0), end = row + static_cast<std::size_t>(reach.x1);
         i < end; ++i) {
      if (i + 8 <= end) {
        std::uint64_t word;
        std::memcpy(&word, mask_.data() + i, sizeof word);
        if ((word & 0x0101010101010101ULL) == 0) {
          i += 7;
          continue;
        }
      }
      const std::uint32_t label = label_[i];
      if (label != 0 && std::find(affected_.begin(), affected_.end(), label - 1) == affected_.end())
        affected_.push_back(label - 1);
    }
  }
  // Dissolve them: their cells become seeds again, with the frontier cells of the rescanned region.
  seeds_.clear();
  for (const std::uint32_t slot : affected_) {
    Cluster& cluster = slots_[slot];
    for (const Cell& c : cluster.cells) {
      const std::size_t i = geometry_.index(c);
      label_[i] = 0;
      seeds_.push_back(i);
    }
    order_.erase(cluster.first);
    cluster.cells.clear();
    cluster.frontier.reset();
    free_slots_.push_back(slot);
  }
  cells_.clear();
  detect_frontier_cells(grid, rescan, mask_, cells_);
  for (const Cell& c : cells_) seeds_.push_back(geometry_.index(c));
  // The wall flags of frontier cells within two cells of the change; each of them is a seed (in
  // the rescanned region, or a cell of a dissolved cluster).
  if (config_.max_wall_contact_fraction < 1.0)
    for (const std::size_t i : seeds_) {
      const Cell c = geometry_.cell(i);
      std::uint8_t& m = mask_[i];
      if ((m & 1) == 0 || !reach.contains(c)) continue;
      m = static_cast<std::uint8_t>((m & ~kNearWallFlag) |
                                    (frontier_detail::occupied_within_two(grid, c) ? kNearWallFlag : 0));
    }
  // Every cell of a new cluster is a seed (a cluster that reaches no dissolved cell and no cell of
  // the rescanned region was not dissolved), so in increasing order the first seed of each new
  // cluster is its first cell in row-major order, the cell a full detection starts it from.
  std::sort(seeds_.begin(), seeds_.end());
  for (const std::size_t i : seeds_)
    if ((mask_[i] & 1) != 0 && label_[i] == 0) grow(grid, i);
}

std::vector<Frontier> IncrementalFrontierDetector::frontiers() const {
  std::vector<Frontier> out;
  out.reserve(order_.size());
  for (const auto& [first, slot] : order_)
    if (slots_[slot].frontier) out.push_back(*slots_[slot].frontier);
  return out;
}

std::size_t IncrementalFrontierDetector::size() const {
  std::size_t n = 0;
  for (const auto& [first, slot] : order_) n += slots_[slot].frontier ? 1 : 0;
  return n;
}

}  // namespace fhdrl
