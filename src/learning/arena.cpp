#include <fhdrl/learning/arena.hpp>
#include <fhdrl/learning/nav_env.hpp>
#include <fhdrl/sim/start_pose.hpp>

#include <algorithm>
#include <cmath>

namespace fhdrl {
namespace {

void fill_rect(OccupancyGrid& grid, const Vec2& lo, const Vec2& hi) {
  const GridGeometry& g = grid.geometry;
  const Cell a = g.cell_of(lo);
  const Cell b = g.cell_of(hi);
  for (int y = std::max(0, a.y); y <= std::min(g.height - 1, b.y); ++y)
    for (int x = std::max(0, a.x); x <= std::min(g.width - 1, b.x); ++x) grid.at({x, y}) = OccupancyGrid::kOccupied;
}

}  // namespace

OccupancyGrid make_arena(const NavEnvConfig& c, Rng& rng) {
  GridGeometry g;
  g.resolution = c.resolution;
  g.width = g.height = static_cast<int>(std::lround(c.arena_size / c.resolution)) + 2;
  g.origin = Vec2(-c.resolution, -c.resolution);  // the inside of the walls spans [0, arena_size]^2
  OccupancyGrid grid(g, OccupancyGrid::kFree);
  for (int i = 0; i < g.width; ++i) {
    grid.at({i, 0}) = grid.at({i, g.height - 1}) = OccupancyGrid::kOccupied;
    grid.at({0, i}) = grid.at({g.width - 1, i}) = OccupancyGrid::kOccupied;
  }
  const double s = c.arena_size;
  const int boxes =
      c.min_boxes + static_cast<int>(rng.uniform_int(static_cast<std::uint64_t>(c.max_boxes - c.min_boxes + 1)));
  for (int i = 0; i < boxes; ++i) {
    const double w = rng.uniform(c.box_min, c.box_max);
    const double h = rng.uniform(c.box_min, c.box_max);
    const Vec2 centre(rng.uniform(0.0, s), rng.uniform(0.0, s));
    fill_rect(grid, centre - Vec2(w / 2, h / 2), centre + Vec2(w / 2, h / 2));
  }
  const int walls = static_cast<int>(rng.uniform_int(static_cast<std::uint64_t>(c.max_walls + 1)));
  for (int i = 0; i < walls; ++i) {
    const double length = rng.uniform(c.wall_min, c.wall_max);
    const bool horizontal = rng.uniform() < 0.5;
    const Vec2 start(rng.uniform(0.0, s), rng.uniform(0.0, s));
    const Vec2 extent = horizontal ? Vec2(length, 0.1) : Vec2(0.1, length);
    fill_rect(grid, start, start + extent);
  }
  return grid;
}

bool StartGoalSampler::draw(const OccupancyGrid& world, double radius, double goal_min, double goal_max, Rng& rng,
                            Pose2& start_pose, Vec2& goal_position) {
  footprint_free_mask(world, radius, true, free_mask_);
  const GridGeometry& g = world.geometry;
  std::size_t free_count = 0;
  for (const auto m : free_mask_) free_count += m;
  if (free_count == 0) return false;
  for (int attempt = 0; attempt < 20; ++attempt) {
    // The k-th free cell, uniform over free cells.
    std::size_t k = static_cast<std::size_t>(rng.uniform_int(free_count));
    std::size_t start_index = 0;
    for (std::size_t i = 0; i < free_mask_.size(); ++i)
      if (free_mask_[i] && k-- == 0) {
        start_index = i;
        break;
      }
    // Goals must be reachable: the start's 4-connected region of footprint-free cells.
    component_.clear();
    stack_.assign(1, start_index);
    std::vector<std::uint8_t>& seen = free_mask_;  // cells of the region are marked 2
    seen[start_index] = 2;
    while (!stack_.empty()) {
      const std::size_t i = stack_.back();
      stack_.pop_back();
      component_.push_back(static_cast<int>(i));
      const Cell c = g.cell(i);
      const Cell next[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
      for (const Cell n : next) {
        if (!g.contains(n)) continue;
        const std::size_t j = g.index(n);
        if (seen[j] == 1) {
          seen[j] = 2;
          stack_.push_back(j);
        }
      }
    }
    const Vec2 start = g.center(g.cell(start_index));
    for (int tries = 0; tries < 100; ++tries) {
      const auto j = static_cast<std::size_t>(component_[rng.uniform_int(component_.size())]);
      const Vec2 goal = g.center(g.cell(j));
      const double d = (goal - start).norm();
      if (d < goal_min || d > goal_max) continue;
      start_pose = Pose2{start.x(), start.y(), rng.uniform(-M_PI, M_PI)};
      goal_position = goal;
      return true;
    }
    for (auto& m : free_mask_) m = m ? 1 : 0;  // unmark the region and try another start
  }
  return false;
}

}  // namespace fhdrl
