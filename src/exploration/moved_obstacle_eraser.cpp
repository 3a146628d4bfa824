#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/moved_obstacle_eraser.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fhdrl {

void MovedObstacleEraserConfig::validate() const {
  require(std::isfinite(forget_after_s) && forget_after_s >= 0.0 && forget_after_s <= 3600.0,
          "moved_obstacles.forget_after_s", "in [0, 3600] seconds", forget_after_s);
  require(std::isfinite(recent_s) && recent_s >= 0.0 && recent_s <= 86400.0, "moved_obstacles.recent_s",
          "in [0, 86400] seconds", recent_s);
  tracker.validate();
}

MovedObstacleEraser::MovedObstacleEraser(const GridGeometry& geometry, const MapperConfig& mapping,
                                         const MovedObstacleEraserConfig& config)
    : geometry_(geometry), mapping_(mapping), config_(config), tracker_(config.tracker) {
  config_.validate();
  if (config_.enabled) {
    marks_.assign(geometry.size(), Mark{});
    marked_at_.assign(geometry.size(), -std::numeric_limits<float>::infinity());
  }
}

void MovedObstacleEraser::observe(const LaserScan& scan, const Pose2& sensor_pose, double time, const Mapper& mapper) {
  if (!config_.enabled) return;
  tracker_.update(scan, sensor_pose, time);
  last_scan_time_ = time;
  hit_cells(scan, sensor_pose, geometry_, mapping_, hit_cell_);
  const OccupancyGrid& map = mapper.grid();
  const std::vector<std::int64_t>& track_of = tracker_.beam_tracks();
  for (const TrackedObstacle& t : tracker_.tracks()) {
    const auto id = static_cast<std::size_t>(t.id);
    if (id >= tracks_.size()) tracks_.resize(id + 1);
    TrackState& state = tracks_[id];
    if (!state.seen) {
      state.seen = true;
      state.first = t.position;
      for (std::size_t beam = 0; beam < track_of.size() && beam < hit_cell_.size(); ++beam)
        if (track_of[beam] == t.id && hit_cell_[beam] >= 0) state.first_cells.push_back(static_cast<std::size_t>(hit_cell_[beam]));
    }
    const double travelled = (t.position - state.first).norm();
    if (!state.moving && tracker_.is_moving(t) && travelled >= std::max(0.2, 2.0 * t.radius) &&
        vacated(state.first_cells, map)) {
      state.moving = true;
      state.first_cells = {};
    }
    saw_motion_ = saw_motion_ || state.moving;
    state.trusted = state.trusted || t.age >= tracker_.config().min_age;
    state.last_alive = time;
  }
  for (std::size_t beam = 0; beam < hit_cell_.size(); ++beam) {
    if (hit_cell_[beam] < 0) continue;
    const auto i = static_cast<std::size_t>(hit_cell_[beam]);
    Mark& m = marks_[i];
    const std::int64_t track = beam < track_of.size() ? track_of[beam] : kNone;
    const CellState before = map.state(geometry_.cell(i));
    if (before != CellState::Occupied) marked_at_[i] = static_cast<float>(time);
    if (before == CellState::Occupied) {
      if (m.track == kNone) continue;  // a wall the return stands on, or an old mark: it stays
      // The mark is renewed by any return: an obstacle beside a wall merges into the wall's
      // segment for a scan or two, and a wall is hit again whenever it is in view.
      if (track != kNone && m.track != kAppeared) m.track = track;
      m.time = time;
      continue;
    }
    if (m.track != kNone) {  // marked before and not yet occupied (a firmly free cell takes several hits)
      if (track != kNone && m.track != kAppeared) m.track = track;
      m.time = time;
      continue;
    }
    if (track != kNone && !m.checked) {
      m.track = track;
    } else if (saw_motion_ && before == CellState::Free && mapper.saturated_free(i)) {
      m.track = kAppeared;
    } else {
      m.track = kNone;
      continue;
    }
    m.before = before;
    m.time = time;
    if (!m.listed) {
      m.listed = true;
      listed_.push_back(i);
    }
  }
}

bool MovedObstacleEraser::vacated(const std::vector<std::size_t>& cells, const OccupancyGrid& map) {
  int free = 0, occupied = 0;
  for (const std::size_t i : cells) {
    free += map.data[i] == OccupancyGrid::kFree;
    occupied += map.data[i] == OccupancyGrid::kOccupied;
  }
  return free >= 2 && free > occupied;
}

std::vector<std::pair<Cell, CellState>> MovedObstacleEraser::take_back(double time, const OccupancyGrid& map) {
  std::vector<std::pair<Cell, CellState>> out;
  if (!config_.enabled) return out;
  std::size_t kept = 0;
  for (const std::size_t i : listed_) {
    Mark& m = marks_[i];
    const bool occupied = map.data[i] == OccupancyGrid::kOccupied;
    if (m.track == kNone || !occupied) {  // a wall after all, or a beam cleared it: nothing to take back
      m.drop();
      continue;
    }
    if (transient(m.track) && time - m.time >= config_.forget_after_s) {
      out.emplace_back(geometry_.cell(i), m.before);
      m.drop();
      continue;
    }
    listed_[kept++] = i;
  }
  listed_.resize(kept);
  taken_back_ += static_cast<long long>(out.size());
  return out;
}

std::vector<std::pair<Cell, CellState>> MovedObstacleEraser::take_back_unchecked(const OccupancyGrid& map) {
  std::vector<std::pair<Cell, CellState>> out;
  if (!config_.enabled || !saw_motion_) return out;
  // Small isolated pieces: 8-connected occupied components no wider than two blobs side by side
  // (two obstacles that met make one segment, too wide for the tracker).
  const int w = geometry_.width, h = geometry_.height;
  const int max_extent =
      std::max(1, static_cast<int>(std::ceil(2.0 * config_.tracker.max_blob_width / geometry_.resolution)));
  std::vector<std::uint8_t> seen(map.data.size(), 0);
  std::vector<Cell> component;
  for (std::size_t start = 0; start < map.data.size(); ++start) {
    if (seen[start] || map.data[start] != OccupancyGrid::kOccupied) continue;
    component.assign(1, geometry_.cell(start));
    seen[start] = 1;
    int x0 = component[0].x, x1 = x0, y0 = component[0].y, y1 = y0;
    bool small = true;
    for (std::size_t head = 0; head < component.size(); ++head) {
      const Cell c = component[head];
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell n{c.x + dx, c.y + dy};
          if (n.x < 0 || n.y < 0 || n.x >= w || n.y >= h) continue;
          const std::size_t j = geometry_.index(n);
          if (seen[j] || map.data[j] != OccupancyGrid::kOccupied) continue;
          seen[j] = 1;
          component.push_back(n);
          x0 = std::min(x0, n.x), x1 = std::max(x1, n.x), y0 = std::min(y0, n.y), y1 = std::max(y1, n.y);
        }
      small = small && x1 - x0 < max_extent && y1 - y0 < max_extent;
    }
    if (!small) continue;
    for (const Cell& c : component) {
      Mark& m = marks_[geometry_.index(c)];
      if (m.checked) continue;
      out.emplace_back(c, m.track >= 0 || m.track == kAppeared ? m.before : CellState::Unknown);
      m.track = kNone;  // dropped from listed_ by the next take_back()
      m.checked = true;
    }
  }
  taken_back_ += static_cast<long long>(out.size());
  return out;
}

std::vector<std::size_t> MovedObstacleEraser::moving_mark_cells(const OccupancyGrid& map) const {
  std::vector<std::size_t> out;
  for (const std::size_t i : listed_) {
    const Mark& m = marks_[i];
    if (transient(m.track) && map.data[i] == OccupancyGrid::kOccupied) out.push_back(i);
  }
  return out;
}

std::vector<std::size_t> MovedObstacleEraser::possibly_moving_cells(const OccupancyGrid& map, double time) const {
  std::vector<std::size_t> out = moving_mark_cells(map);
  if (!config_.enabled || !saw_motion_) return out;
  const float since = static_cast<float>(time - config_.recent_s);
  for (std::size_t i = 0; i < map.data.size(); ++i)
    if (map.data[i] == OccupancyGrid::kOccupied && marked_at_[i] >= since) out.push_back(i);
  return out;
}

int MovedObstacleEraser::moving_marks(const OccupancyGrid& map) const {
  return static_cast<int>(moving_mark_cells(map).size());
}

}  // namespace fhdrl

