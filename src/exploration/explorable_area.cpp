#include <fhdrl/core/error.hpp>
#include <fhdrl/core/grid_line.hpp>
#include <fhdrl/exploration/explorable_area.hpp>
#include <fhdrl/sim/static_geometry.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fhdrl {

OccupancyGrid solid_ground_truth(const OccupancyGrid& ground_truth, bool unknown_is_solid) {
  OccupancyGrid solid = ground_truth;
  for (std::size_t i = 0; i < solid.data.size(); ++i)
    if (is_solid_cell(ground_truth, ground_truth.geometry.cell(i), unknown_is_solid)) solid.data[i] = OccupancyGrid::kOccupied;
  return solid;
}

MissedTotals missed_totals(const std::vector<MissedPatch>& patches) {
  MissedTotals t;
  for (const MissedPatch& p : patches) {
    t.area_m2 += p.area_m2;
    t.marked_occupied_m2 += p.area_m2 * p.marked_occupied / p.cells;
  }
  t.unknown_m2 = t.area_m2 - t.marked_occupied_m2;
  return t;
}

ExplorableArea::ExplorableArea(const OccupancyGrid& ground_truth, const Pose2& start, const InflationConfig& inflation,
                               bool unknown_is_solid)
    : geometry_(ground_truth.geometry), mask_(ground_truth.geometry.size(), 0) {
  const GridGeometry& g = geometry_;
  const Costmap costmap = inflate(solid_ground_truth(ground_truth, unknown_is_solid), inflation);
  const Cell start_cell = g.cell_of(start.position());
  if (!g.contains(start_cell) || !Costmap::traversable(costmap.at(start_cell))) {
    std::ostringstream os;
    os << "start (" << start.x << ", " << start.y << ") is not a cell the robot centre may occupy "
       << "(too close to an obstacle or off the map)";
    throw ParameterError("start", os.str());
  }

  // Cells the robot centre reaches: flood fill over traversable costmap cells.
  std::vector<std::uint8_t> reached(g.size(), 0);
  std::vector<std::size_t> queue{g.index(start_cell)};
  reached[queue.front()] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Cell c = g.cell(queue[head]);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if ((dx == 0 && dy == 0) || !g.contains(n)) continue;
        const std::size_t i = g.index(n);
        if (reached[i] || !Costmap::traversable(costmap.data[i])) continue;
        reached[i] = 1;
        queue.push_back(i);
      }
    }
  }

  // The body reaches a disc around every centre cell; stamping the disc on the boundary of the
  // reached set is enough, since the interior is reached already. A disc cell counts only when the
  // straight line from the centre cell to it crosses free cells alone (a supercover, so a diagonal
  // wall stops it too): the disc is wider than the body, and without the line it would reach
  // through a wall thinner than the extra cell into free space on the far side that no pose of the
  // robot can see.
  const int r = static_cast<int>(std::ceil(inflation.inscribed_radius / g.resolution)) + 1;
  const double r2 = static_cast<double>(r) * r;
  const auto free_at = [&](Cell c) {
    return g.contains(c) && OccupancyGrid::classify(ground_truth.data[g.index(c)]) == CellState::Free;
  };
  const auto in_sight = [&](Cell from, Cell to) {
    return walk_supercover(from.x + 0.5, from.y + 0.5, to.x + 0.5, to.y + 0.5, free_at);
  };
  for (std::size_t i : queue) {
    mask_[i] = 1;
    const Cell c = g.cell(i);
    bool boundary = false;
    for (int dy = -1; dy <= 1 && !boundary; ++dy)
      for (int dx = -1; dx <= 1 && !boundary; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        boundary = !g.contains(n) || !reached[g.index(n)];
      }
    if (!boundary) continue;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if (dx * dx + dy * dy > r2 || !g.contains(n)) continue;
        std::uint8_t& m = mask_[g.index(n)];
        if (!m && in_sight(c, n)) m = 1;
      }
  }
  for (std::size_t i = 0; i < mask_.size(); ++i) {
    mask_[i] = mask_[i] && OccupancyGrid::classify(ground_truth.data[i]) == CellState::Free;
    count_ += mask_[i];
  }
}

double ExplorableArea::area_m2() const { return static_cast<double>(count_) * geometry_.resolution * geometry_.resolution; }

double ExplorableArea::exploration_rate(const OccupancyGrid& explored) const {
  if (count_ == 0) return 0.0;
  std::size_t known = 0;
  const std::size_t n = mask_.size();
  const std::int8_t* data = explored.data.data();
  for (std::size_t i = 0; i < n; ++i)
    known += mask_[i] & static_cast<std::uint8_t>(data[i] >= 0 && data[i] < OccupancyGrid::kOccupiedThreshold);
  return 100.0 * static_cast<double>(known) / static_cast<double>(count_);
}

std::vector<MissedPatch> ExplorableArea::missed_patches(const OccupancyGrid& explored) const {
  const GridGeometry& g = geometry_;
  const auto missed = [&](std::size_t i) { return mask_[i] && OccupancyGrid::classify(explored.data[i]) != CellState::Free; };
  std::vector<std::uint8_t> visited(mask_.size(), 0);
  std::vector<std::size_t> queue;
  std::vector<MissedPatch> patches;
  for (std::size_t seed = 0; seed < mask_.size(); ++seed) {
    if (visited[seed] || !missed(seed)) continue;
    queue.assign(1, seed);
    visited[seed] = 1;
    long long sum_x = 0, sum_y = 0;
    int occupied = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Cell c = g.cell(queue[head]);
      sum_x += c.x;
      sum_y += c.y;
      occupied += OccupancyGrid::classify(explored.data[queue[head]]) == CellState::Occupied ? 1 : 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell n{c.x + dx, c.y + dy};
          if (!g.contains(n)) continue;
          const std::size_t j = g.index(n);
          if (visited[j] || !missed(j)) continue;
          visited[j] = 1;
          queue.push_back(j);
        }
    }
    const double count = static_cast<double>(queue.size());
    MissedPatch p;
    p.cells = static_cast<int>(queue.size());
    p.marked_occupied = occupied;
    p.area_m2 = count * g.resolution * g.resolution;
    p.centroid = g.center({0, 0}) + g.resolution * Vec2(static_cast<double>(sum_x) / count, static_cast<double>(sum_y) / count);
    patches.push_back(p);
  }
  std::stable_sort(patches.begin(), patches.end(), [](const MissedPatch& a, const MissedPatch& b) { return a.cells > b.cells; });
  return patches;
}

void ExplorableArea::track(const OccupancyGrid& explored, const CellRect& changed) {
  if (known_.size() != mask_.size()) known_.assign(mask_.size(), 0);
  const CellRect r = changed.clipped(geometry_.bounds());
  if (r.empty()) return;
  const std::int8_t* data = explored.data.data();
  for (int y = r.y0; y < r.y1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * geometry_.width;
    for (std::size_t i = row + r.x0; i < row + r.x1; ++i) {
      const std::uint8_t now = mask_[i] & static_cast<std::uint8_t>(data[i] >= 0 && data[i] < OccupancyGrid::kOccupiedThreshold);
      known_count_ += now;
      known_count_ -= known_[i];
      known_[i] = now;
    }
  }
}

double ExplorableArea::tracked_rate() const {
  if (count_ == 0) return 0.0;
  return 100.0 * static_cast<double>(known_count_) / static_cast<double>(count_);
}

}  // namespace fhdrl
