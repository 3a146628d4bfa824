#include <fhdrl/frontier/frontier_cells.hpp>

#include "frontier/cluster_filters.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>

namespace fhdrl {
namespace {

// Bytes are compared as unsigned: ROS unknown (-1) and every negative value have the top bit set,
// and "free" (0..64) is exactly the unsigned range [0, 65).
constexpr std::uint8_t kFreeLimit = static_cast<std::uint8_t>(OccupancyGrid::kOccupiedThreshold);
constexpr std::uint64_t kHigh = 0x8080808080808080ULL;
constexpr std::uint64_t kLow7 = 0x7F7F7F7F7F7F7F7FULL;
// (b & 0x7F) + kFreeBias sets the top bit exactly when (b & 0x7F) >= 65, without carrying into the
// next byte (127 + 63 < 256).
constexpr std::uint64_t kFreeBias = 0x0101010101010101ULL * (128u - kFreeLimit);

inline std::uint64_t load8(const std::int8_t* p) {
  std::uint64_t w;
  std::memcpy(&w, p, sizeof w);
  return w;
}

// 16 cells at a time with the compiler's generic vectors (SSE2 on x86-64, NEON on ARM, plain
// scalar code elsewhere).
using Bytes16 = std::uint8_t __attribute__((vector_size(16)));

inline Bytes16 load16(const std::int8_t* p) {
  Bytes16 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// 1 for every frontier cell of 16 (free, and one of the four neighbours unknown), else 0.
inline Bytes16 frontier16(const std::int8_t* row, const std::int8_t* up, const std::int8_t* down, int x) {
  const Bytes16 free = reinterpret_cast<Bytes16>(load16(row + x) < (Bytes16{} + kFreeLimit));
  const Bytes16 unknown_top = load16(row + x - 1) | load16(row + x + 1) | load16(up + x) | load16(down + x);
  return free & (unknown_top >> 7);
}

template <class Push>
inline void push_cells(std::uint64_t hit, int x, Push&& push) {
  for (std::uint64_t bits = hit; bits != 0; bits &= bits - 1) push(x + (__builtin_ctzll(bits) >> 3));
}

inline bool unknown(std::int8_t v) { return v < 0; }
inline bool free_cell(std::int8_t v) { return static_cast<std::uint8_t>(v) < kFreeLimit; }

// One cell with full bounds checks, for the edge columns and the row tails.
inline std::uint8_t frontier_at(const std::int8_t* row, const std::int8_t* up, const std::int8_t* down, int x,
                                int width) {
  if (!free_cell(row[x])) return 0;
  const bool u = (x > 0 && unknown(row[x - 1])) || (x + 1 < width && unknown(row[x + 1])) ||
                 (up != nullptr && unknown(up[x])) || (down != nullptr && unknown(down[x]));
  return u ? 1 : 0;
}

// The scan, appending the frontier cells found to *cells (row-major order) when cells is not null.
// With flag_near_walls, frontier cells with an occupied cell within two cells also get
// frontier_detail::kNearWallFlag, tested here while the grid rows around the row are in the cache.
void scan(const OccupancyGrid& grid, const CellRect& region, std::vector<std::uint8_t>& mask, std::vector<Cell>* cells,
          bool flag_near_walls = false) {
  const GridGeometry& g = grid.geometry;
  assert(mask.size() == g.size());
  assert(grid.data.size() == g.size());
  const CellRect r = region.clipped(g.bounds());
  if (r.empty()) return;
  const int w = g.width;
  const int h = g.height;
  // The interior span where all 4 neighbours exist in x and the 16- and 8-byte loads at x - 1 onwards
  // stay in the row: 16 cells a step, then 8 for what is left, then one by one.
  const int xi0 = std::max(r.x0, 1);
  const int xi1 = std::min(r.x1, w - 1);
  for (int y = r.y0; y < r.y1; ++y) {
    const std::int8_t* row = grid.data.data() + static_cast<std::size_t>(y) * w;
    const std::int8_t* up = y + 1 < h ? row + w : nullptr;
    const std::int8_t* down = y > 0 ? row - w : nullptr;
    std::uint8_t* out = mask.data() + static_cast<std::size_t>(y) * w;
    // A frontier cell found at x: listed, and flagged when asked.
    const auto found = [&](int x) {
      if (cells != nullptr) cells->push_back(Cell{x, y});
      if (flag_near_walls && frontier_detail::occupied_within_two(grid, {x, y}))
        out[x] |= frontier_detail::kNearWallFlag;
    };
    const bool listing = cells != nullptr || flag_near_walls;
    const auto keep = [&](int x) {
      if (listing && out[x] != 0) found(x);
    };
    if (r.x0 == 0) {
      out[0] = frontier_at(row, up, down, 0, w);
      keep(0);
    }
    // A missing row above/below is replaced by the row itself: a cell that is free is not unknown,
    // so it adds nothing, and a cell that is not free is rejected anyway.
    const std::int8_t* up_or_row = up != nullptr ? up : row;
    const std::int8_t* down_or_row = down != nullptr ? down : row;
    int x = xi0;
    for (; x + 16 <= xi1; x += 16) {
      const Bytes16 hit = frontier16(row, up_or_row, down_or_row, x);
      std::memcpy(out + x, &hit, sizeof hit);
      if (listing) {
        std::uint64_t half[2];
        std::memcpy(half, &hit, sizeof half);
        if ((half[0] | half[1]) == 0) continue;
        push_cells(half[0], x, found);
        push_cells(half[1], x + 8, found);
      }
    }
    for (; x + 8 <= xi1; x += 8) {
      const std::uint64_t c = load8(row + x);
      const std::uint64_t not_free = (c | ((c & kLow7) + kFreeBias)) & kHigh;
      const std::uint64_t unk =
          (load8(row + x - 1) | load8(row + x + 1) | load8(up_or_row + x) | load8(down_or_row + x)) & kHigh;
      const std::uint64_t hit = (unk & ~not_free) >> 7;
      std::memcpy(out + x, &hit, sizeof hit);
      if (listing) push_cells(hit, x, found);
    }
    for (; x < xi1; ++x) {
      out[x] = frontier_at(row, up, down, x, w);
      keep(x);
    }
    if (r.x1 == w && w > 1) {
      out[w - 1] = frontier_at(row, up, down, w - 1, w);
      keep(w - 1);
    }
  }
}

}  // namespace

void detect_frontier_cells(const OccupancyGrid& grid, const CellRect& region, std::vector<std::uint8_t>& mask) {
  scan(grid, region, mask, nullptr);
}

void detect_frontier_cells(const OccupancyGrid& grid, const CellRect& region, std::vector<std::uint8_t>& mask,
                           std::vector<Cell>& cells) {
  scan(grid, region, mask, &cells);
}

namespace frontier_detail {

void detect_flagged_frontier_cells(const OccupancyGrid& grid, std::vector<std::uint8_t>& mask, std::vector<Cell>& cells,
                                   bool flag_near_walls) {
  mask.resize(grid.geometry.size());
  cells.clear();
  scan(grid, grid.geometry.bounds(), mask, &cells, flag_near_walls);
}

}  // namespace frontier_detail

void detect_frontier_cells(const OccupancyGrid& grid, std::vector<std::uint8_t>& mask) {
  mask.resize(grid.geometry.size());
  detect_frontier_cells(grid, grid.geometry.bounds(), mask);
}

}  // namespace fhdrl
