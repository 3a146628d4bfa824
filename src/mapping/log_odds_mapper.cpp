#include <fhdrl/core/grid_line.hpp>
#include <fhdrl/mapping/log_odds_mapper.hpp>

#include <fhdrl/core/error.hpp>

#include "mapping/beam_model.hpp"

#include <algorithm>
#include <climits>
#include <type_traits>

namespace fhdrl {

using mapping_detail::logit;

LogOddsMapper::LogOddsMapper(const GridGeometry& geometry, const MapperConfig& config) : geometry_(geometry) {
  mapping_detail::validate_geometry(geometry);
  config.validate();
  grid_ = OccupancyGrid(geometry, OccupancyGrid::kUnknown);
  cells_.assign(geometry.size(), CellEvidence{});
  hit_ = logit(config.prob_hit);
  miss_ = logit(config.prob_miss);
  min_ = logit(config.clamp_min);
  max_ = logit(config.clamp_max);
  threshold_ = logit(config.occupancy_threshold);
  hit_extension_ = config.hit_extension;
  hit_offset_ = mapping_detail::hit_offset(config);
}

std::optional<float> LogOddsMapper::log_odds(Cell c) const {
  if (!geometry_.contains(c)) return std::nullopt;
  const std::size_t i = geometry_.index(c);
  if (grid_.data[i] == OccupancyGrid::kUnknown) return std::nullopt;
  return cells_[i].log_odds;
}

void LogOddsMapper::apply(CellEvidence& cell, std::size_t index, float delta) {
  // Same float arithmetic as OctoMap's updateNodeLogOdds (add, then clamp), so both agree bit for bit.
  float l = cell.log_odds + delta;
  l = l < min_ ? min_ : (l > max_ ? max_ : l);
  cell.log_odds = l;
  const std::int8_t value = l > threshold_ ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
  if (grid_.data[index] == value) return;
  grid_.data[index] = value;
  const int x = static_cast<int>(index % static_cast<std::size_t>(geometry_.width));
  const int y = static_cast<int>(index / static_cast<std::size_t>(geometry_.width));
  changed_x0_ = std::min(changed_x0_, x);
  changed_y0_ = std::min(changed_y0_, y);
  changed_x1_ = std::max(changed_x1_, x + 1);
  changed_y1_ = std::max(changed_y1_, y + 1);
}

void LogOddsMapper::trace_free(const Vec2& from, const Vec2& to) {
  const GridGeometry& g = geometry_;
  const Vec2 delta = to - from;
  const double length = delta.norm();
  if (!(length > 0.0)) return;
  const Vec2 dir = delta / length;
  const Cell end = g.cell_of(to);
  Cell cell = g.cell_of(from);
  if (cell == end) return;
  if (!g.contains(cell)) {
    // Sensor off the grid: start at the first cell the ray enters (slab clipping).
    double t0 = 0.0, t1 = length;
    const Vec2 lo = g.origin, hi = g.max_corner();
    for (int a = 0; a < 2; ++a) {
      if (dir[a] == 0.0) {
        if (from[a] < lo[a] || from[a] >= hi[a]) return;
        continue;
      }
      double ta = (lo[a] - from[a]) / dir[a], tb = (hi[a] - from[a]) / dir[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 >= t1) return;
    cell = g.cell_of(from + t0 * dir);
    cell.x = std::clamp(cell.x, 0, g.width - 1);
    cell.y = std::clamp(cell.y, 0, g.height - 1);
    if (cell == end) return;
  }

  // Boundaries are measured from `from` even after clipping, so the cells visited are those of the
  // unclipped ray; ties step in y first, as OctoMap's computeRayKeys.
  GridRay ray = GridRay::in_metres(g, from.x(), from.y(), dir.x(), dir.y(), cell);
  const std::ptrdiff_t row = ray.step_y * static_cast<std::ptrdiff_t>(g.width);
  // Locals, not members: stores into the cells could otherwise alias them and force reloads.
  CellEvidence* const cells = cells_.data();
  const std::uint32_t epoch = epoch_;
  const float saturated_free = min_;
  const unsigned width = static_cast<unsigned>(g.width), height = static_cast<unsigned>(g.height);
  std::ptrdiff_t index = static_cast<std::ptrdiff_t>(g.index(cell));
  // One walk, compiled twice: with the grid-bounds test per step, and without it where it cannot
  // fire (below).
  const auto walk = [&](auto test_bounds) {
    for (;;) {
      CellEvidence& evidence = cells[index];
      if (evidence.stamp != epoch) {
        evidence.stamp = epoch;
        // A cell at the lower clamp is already free and a miss cannot move it.
        if (evidence.log_odds > saturated_free) apply(evidence, static_cast<std::size_t>(index), miss_);
      }
      const int along_x = ray.advance();
      index += along_x * ray.step_x + (1 - along_x) * row;
      if constexpr (decltype(test_bounds)::value) {
        if (static_cast<unsigned>(ray.cell.x) >= width || static_cast<unsigned>(ray.cell.y) >= height) return;
      }
      if (ray.cell == end) return;
      if (ray.exit_t() > length) return;
    }
  };
  // The walk moves monotonically in x and y from a cell on the grid towards `end`. It stops at
  // `end`, or, where rounding makes it cross the boundary beyond `end`'s column (row) first, it may
  // go on in that next column (row) until the parameter passes the length: the far side of that one
  // column lies a whole cell's parameter beyond the length, far more than any rounding. So every
  // cell it reaches lies within one cell of the box of the start and `end`, which is on the grid
  // when `end` is not on its border: then the grid's bounds need no test.
  if (end.x > 0 && end.y > 0 && end.x < g.width - 1 && end.y < g.height - 1) walk(std::false_type{});
  else walk(std::true_type{});
}

void LogOddsMapper::integrate(const LaserScan& scan, const Pose2& sensor_pose) {
  if (++epoch_ == 0) {
    for (CellEvidence& c : cells_) c.stamp = 0;
    epoch_ = 1;
  }
  changed_x0_ = changed_y0_ = INT_MAX;
  changed_x1_ = changed_y1_ = INT_MIN;
  const Vec2 origin = sensor_pose.position();
  if (origin.allFinite() && std::isfinite(sensor_pose.yaw)) {
    // Endpoints first: a cell hit anywhere in this scan takes the hit and no miss.
    mapping_detail::for_each_beam(scan, sensor_pose, hit_extension_, hit_offset_,
                                  [&](const Vec2& end, const Vec2&, bool hit, std::size_t) {
      if (!hit) return;
      const Cell c = geometry_.cell_of(end);
      if (!geometry_.contains(c)) return;
      const std::size_t i = geometry_.index(c);
      CellEvidence& cell = cells_[i];
      if (cell.stamp == epoch_) return;
      cell.stamp = epoch_;
      apply(cell, i, hit_);
    });
    mapping_detail::for_each_beam(scan, sensor_pose, hit_extension_, hit_offset_,
                                  [&](const Vec2&, const Vec2& free_end, bool, std::size_t) { trace_free(origin, free_end); });
  }
  changed_ = changed_x0_ <= changed_x1_ ? CellRect{changed_x0_, changed_y0_, changed_x1_, changed_y1_} : CellRect{};
}

bool LogOddsMapper::saturated_free(std::size_t index) const {
  return index < cells_.size() && grid_.data[index] == OccupancyGrid::kFree && cells_[index].log_odds <= min_;
}

CellRect LogOddsMapper::reset_cells(const std::vector<std::pair<Cell, CellState>>& cells) {
  CellRect changed;
  for (const auto& [c, state] : cells) {
    if (state == CellState::Occupied)
      throw ParameterError("reset_cells.state", "must be Unknown or Free, got Occupied");
    if (!geometry_.contains(c)) continue;
    const std::size_t i = geometry_.index(c);
    const bool unknown = state == CellState::Unknown;
    cells_[i].log_odds = unknown ? 0.0f : miss_;
    const std::int8_t value = unknown ? OccupancyGrid::kUnknown : OccupancyGrid::kFree;
    if (grid_.data[i] == value) continue;
    grid_.data[i] = value;
    changed = changed.united({c.x, c.y, c.x + 1, c.y + 1});
  }
  return changed;
}

}  // namespace fhdrl
