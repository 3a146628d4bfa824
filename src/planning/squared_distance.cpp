#include "planning/squared_distance.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>

namespace fhdrl::planning_detail {

void squared_distance_transform(const std::uint8_t* mask, int w, int h, std::vector<std::int64_t>& out,
                                std::vector<std::int64_t>& cells, std::vector<double>& breaks) {
  const std::size_t width = static_cast<std::size_t>(std::max(w, 0));
  out.assign(width * static_cast<std::size_t>(std::max(h, 0)), kUnreachable);
  if (w <= 0 || h <= 0) return;

  // Columns, a row at a time (so the inner loops run along memory): the distance to the nearest
  // obstacle above, then the smaller of that and the distance to the nearest one below.
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* m = mask + static_cast<std::size_t>(y) * width;
    std::int64_t* d = out.data() + static_cast<std::size_t>(y) * width;
    const std::int64_t* above = y > 0 ? d - width : nullptr;
    for (std::size_t x = 0; x < width; ++x) {
      if (m[x] == 0) d[x] = 0;
      else if (above != nullptr && above[x] < kUnreachable) d[x] = above[x] + 1;
    }
  }
  for (int y = h - 2; y >= 0; --y) {
    std::int64_t* d = out.data() + static_cast<std::size_t>(y) * width;
    const std::int64_t* below = d + width;
    for (std::size_t x = 0; x < width; ++x)
      if (below[x] < kUnreachable) d[x] = std::min(d[x], below[x] + 1);
  }

  // Rows: the lower envelope of the parabolas (q - p)² + column(p)² over the cells p with an
  // obstacle somewhere in their column.
  // v: the envelope's parabolas (their cells), z: where each starts to be the lowest, f: the row's
  // squared column distances.
  cells.resize(2 * width);
  breaks.resize(width + 1);
  std::int64_t* v = cells.data();
  std::int64_t* f = cells.data() + width;
  double* z = breaks.data();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int y = 0; y < h; ++y) {
    std::int64_t* d = out.data() + static_cast<std::size_t>(y) * width;
    for (std::size_t x = 0; x < width; ++x) f[x] = d[x] < kUnreachable ? d[x] * d[x] : kUnreachable;
    // Where parabola q falls below parabola p (p < q): their intersection's abscissa.
    const auto meet = [f](std::int64_t p, std::int64_t q) {
      return static_cast<double>((f[q] + q * q) - (f[p] + p * p)) / static_cast<double>(2 * (q - p));
    };
    int k = -1;
    for (std::int64_t q = 0; q < static_cast<std::int64_t>(width); ++q) {
      if (f[q] >= kUnreachable) continue;
      if (k < 0) {
        k = 0;
        v[0] = q;
        z[0] = -kInf;
        continue;
      }
      double s = meet(v[k], q);
      while (s <= z[k]) s = meet(v[--k], q);  // z[0] is -inf, so k stays >= 0
      ++k;
      v[k] = q;
      z[k] = s;
    }
    if (k < 0) continue;  // no obstacle in any column of the window: the whole row stays unreachable
    z[k + 1] = kInf;
    int j = 0;
    for (std::int64_t q = 0; q < static_cast<std::int64_t>(width); ++q) {
      while (z[j + 1] < static_cast<double>(q)) ++j;
      const std::int64_t dx = q - v[j];
      d[q] = dx * dx + f[v[j]];
    }
  }
}

}  // namespace fhdrl::planning_detail
