#include <fhdrl/scoring/information_gain.hpp>

#include <fhdrl/core/error.hpp>
#include <fhdrl/core/grid_line.hpp>

#include <algorithm>
#include <climits>
#include <cmath>

namespace fhdrl {

void InformationGainConfig::validate() const {
  require(std::isfinite(range_m) && range_m > 0.0, "heuristic.gain_range_m", "finite and > 0 metres", range_m);
  require(rays >= 8 && rays <= 100000, "heuristic.gain_rays", "in [8, 100000]", rays);
}

InformationGain::InformationGain(const InformationGainConfig& config) : config_((config.validate(), config)) {}

double InformationGain::visible_unknown_m2(const Costmap& costmap, Cell viewpoint) {
  const GridGeometry& g = costmap.geometry;
  if (!g.contains(viewpoint)) return 0.0;
  if (seen_.size() != g.size()) {
    seen_.assign(g.size(), 0);
    stamp_ = 0;
  }
  if (++stamp_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0);
    stamp_ = 1;
  }
  const double range_cells = config_.range_m / g.resolution;
  std::size_t unknown = 0;
  for (int k = 0; k < config_.rays; ++k) {
    const double angle = 2.0 * M_PI * k / config_.rays;
    GridRay ray = GridRay::in_cells(viewpoint.x + 0.5, viewpoint.y + 0.5, std::cos(angle), std::sin(angle));
    while (ray.exit_t() <= range_cells) {
      ray.advance();
      if (!g.contains(ray.cell)) break;
      const std::size_t i = g.index(ray.cell);
      const std::uint8_t v = costmap.data[i];
      if (v == Costmap::kLethal) break;
      if (v == Costmap::kNoInformation && seen_[i] != stamp_) {
        seen_[i] = stamp_;
        ++unknown;
      }
    }
  }
  return static_cast<double>(unknown) * g.resolution * g.resolution;
}

void InformationGain::refresh(const Costmap& costmap) {
  const GridGeometry& g = costmap.geometry;
  if (!(previous_geometry_ == g) || previous_.size() != costmap.data.size()) {
    cache_.clear();
  } else {
    int x0 = INT_MAX, y0 = INT_MAX, x1 = INT_MIN, y1 = INT_MIN;
    for (int y = 0; y < g.height; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * g.width;
      if (std::equal(costmap.data.begin() + row, costmap.data.begin() + row + g.width, previous_.begin() + row))
        continue;
      for (int x = 0; x < g.width; ++x) {
        if (costmap.data[row + x] == previous_[row + x]) continue;
        x0 = std::min(x0, x), x1 = std::max(x1, x);
        y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
    if (x0 <= x1) {
      const int reach = static_cast<int>(std::ceil(config_.range_m / g.resolution)) + 1;
      for (auto it = cache_.begin(); it != cache_.end();) {
        const Cell c = g.cell(it->first);
        const bool near = c.x >= x0 - reach && c.x <= x1 + reach && c.y >= y0 - reach && c.y <= y1 + reach;
        it = near ? cache_.erase(it) : std::next(it);
      }
    }
  }
  previous_ = costmap.data;
  previous_geometry_ = g;
}

double InformationGain::cached(const Costmap& costmap, Cell viewpoint) {
  if (!costmap.geometry.contains(viewpoint)) return 0.0;
  const std::size_t key = costmap.geometry.index(viewpoint);
  if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
  ++computed_;
  const double gain = visible_unknown_m2(costmap, viewpoint);
  cache_.emplace(key, gain);
  return gain;
}

}  // namespace fhdrl
