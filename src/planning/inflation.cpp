#include <fhdrl/core/error.hpp>
#include <fhdrl/planning/inflation.hpp>

#include "planning/squared_distance.hpp"

#include <algorithm>
#include <cmath>

namespace fhdrl {

void InflationConfig::validate() const {
  require(std::isfinite(inscribed_radius) && inscribed_radius >= 0.0, "InflationConfig.inscribed_radius",
          ">= 0 metres (finite)", inscribed_radius);
  require(std::isfinite(inflation_radius) && inflation_radius >= 0.0, "InflationConfig.inflation_radius",
          ">= 0 metres (finite)", inflation_radius);
  require(inflation_radius >= inscribed_radius, "InflationConfig.inflation_radius",
          ">= inscribed_radius (Nav2 warns: the robot would touch obstacles)", inflation_radius);
  require(std::isfinite(cost_scaling_factor) && cost_scaling_factor >= 0.0, "InflationConfig.cost_scaling_factor",
          ">= 0 per metre (finite)", cost_scaling_factor);
}

std::uint8_t CostmapInflater::cost_at_distance(double distance_cells, double resolution,
                                               const InflationConfig& config) {
  if (distance_cells == 0.0) return Costmap::kLethal;
  const double metres = distance_cells * resolution;
  if (metres <= config.inscribed_radius) return Costmap::kInscribed;
  const double factor = std::exp(-config.cost_scaling_factor * (metres - config.inscribed_radius));
  return static_cast<std::uint8_t>((Costmap::kInscribed - 1) * factor);
}

CostmapInflater::CostmapInflater(const InflationConfig& config) : config_(config) { config_.validate(); }

void CostmapInflater::prepare_costs(double resolution) {
  if (resolution == table_resolution_) return;
  table_resolution_ = resolution;
  cell_radius_ = static_cast<int>(std::max(0.0, std::ceil(config_.inflation_radius / resolution)));
  // Distances between cell centres are square roots of integers, so a table over the squared
  // distance gives each cell Nav2's exact cost without an exp per cell.
  const std::size_t max_squared = static_cast<std::size_t>(cell_radius_) * cell_radius_;
  cost_by_squared_.resize(max_squared + 1);
  for (std::size_t d2 = 0; d2 <= max_squared; ++d2)
    cost_by_squared_[d2] = cost_at_distance(std::sqrt(static_cast<double>(d2)), resolution, config_);
}

void CostmapInflater::inflate(const OccupancyGrid& grid, Costmap& out) {
  const GridGeometry& g = grid.geometry;
  require(g.resolution > 0.0, "grid.geometry.resolution", "positive metres per cell", g.resolution);
  require(grid.data.size() == g.size(), "grid.data", "of size width*height, size",
          static_cast<double>(grid.data.size()));
  out.geometry = g;
  out.data.resize(g.size());
  prepare_costs(g.resolution);
  recompute(grid, g.bounds(), out);
}

void CostmapInflater::inflate_region(const OccupancyGrid& grid, const CellRect& changed, Costmap& out) {
  const GridGeometry& g = grid.geometry;
  if (!(out.geometry == g) || out.data.size() != g.size() || grid.data.size() != g.size()) {
    inflate(grid, out);
    return;
  }
  prepare_costs(g.resolution);
  // A changed cell moves costs at most cell_radius_ away from it.
  recompute(grid, changed.inflated(cell_radius_).clipped(g.bounds()), out);
}

void CostmapInflater::recompute(const OccupancyGrid& grid, const CellRect& write, Costmap& out) {
  if (write.empty()) return;
  const GridGeometry& g = grid.geometry;
  // Costs inside `write` depend only on obstacles within cell_radius_ of it.
  const CellRect read = write.inflated(cell_radius_).clipped(g.bounds());
  const int w = read.x1 - read.x0;
  const int h = read.y1 - read.y0;
  mask_.resize(static_cast<std::size_t>(w) * h);
  bool any_lethal = false;
  for (int y = read.y0; y < read.y1; ++y) {
    const std::int8_t* src = grid.data.data() + g.index({read.x0, y});
    std::uint8_t* mask = mask_.data() + static_cast<std::size_t>(y - read.y0) * w;
    for (int x = 0; x < w; ++x) {
      const bool lethal = OccupancyGrid::classify(src[x]) == CellState::Occupied;
      mask[x] = lethal ? 0 : 1;
      any_lethal |= lethal;
    }
  }
  // Static layer: occupied -> lethal, unknown -> no information, free -> free.
  for (int y = write.y0; y < write.y1; ++y) {
    const std::int8_t* src = grid.data.data() + g.index({write.x0, y});
    std::uint8_t* dst = out.data.data() + g.index({write.x0, y});
    for (int x = 0; x < write.x1 - write.x0; ++x) {
      switch (OccupancyGrid::classify(src[x])) {
        case CellState::Occupied: dst[x] = Costmap::kLethal; break;
        case CellState::Unknown: dst[x] = Costmap::kNoInformation; break;
        case CellState::Free: dst[x] = Costmap::kFreeSpace; break;
      }
    }
  }
  if (!any_lethal || cell_radius_ == 0) return;  // Nav2 skips inflation when the radius rounds to 0 cells

  planning_detail::squared_distance_transform(mask_.data(), w, h, distance_, envelope_cells_, envelope_breaks_);

  // Cells farther than cell_radius_ get no cost (Nav2's cut-off at the inflation radius).
  const auto max_squared = static_cast<std::int64_t>(cost_by_squared_.size() - 1);
  for (int y = write.y0; y < write.y1; ++y) {
    const std::int64_t* dist = distance_.data() + static_cast<std::size_t>(y - read.y0) * w + (write.x0 - read.x0);
    std::uint8_t* dst = out.data.data() + g.index({write.x0, y});
    for (int x = 0; x < write.x1 - write.x0; ++x) {
      const std::int64_t d2 = dist[x];
      if (d2 > max_squared) continue;
      const std::uint8_t cost = cost_by_squared_[d2];
      std::uint8_t& cell = dst[x];
      if (cell == Costmap::kNoInformation) {
        const bool take = config_.inflate_unknown ? cost > Costmap::kFreeSpace : cost >= Costmap::kInscribed;
        if (take) cell = cost;
      } else {
        cell = std::max(cell, cost);
      }
    }
  }
}

Costmap inflate(const OccupancyGrid& grid, const InflationConfig& config) {
  Costmap out;
  inflate(grid, config, out);
  return out;
}

void inflate(const OccupancyGrid& grid, const InflationConfig& config, Costmap& out) {
  CostmapInflater(config).inflate(grid, out);
}

}  // namespace fhdrl
