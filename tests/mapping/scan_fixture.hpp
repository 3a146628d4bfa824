#pragma once
// Test helpers: exact scans of a ground-truth grid and a path of poses through it, with no
// dependency on the sim module.
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <string>
#include <vector>

#include "../test_paths.hpp"

namespace fhdrl::test {

/// Where a ray first enters a non-free cell (occupied or unknown both block, as walls do).
struct TruthHit {
  double range = 0.0;  ///< metres from the ray origin to the entry point
  Cell cell;
};

/// Walks the grid cell by cell (exact traversal) from o along angle (map frame, radians).
inline std::optional<TruthHit> cast_ray(const OccupancyGrid& truth, const Vec2& o, double angle, double max_range) {
  const GridGeometry& g = truth.geometry;
  Cell c = g.cell_of(o);
  if (!g.contains(c)) return std::nullopt;
  if (!truth.is_free(c)) return TruthHit{0.0, c};
  const double dx = std::cos(angle), dy = std::sin(angle);
  const double inf = std::numeric_limits<double>::infinity();
  const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  double tx = sx ? (g.origin.x() + (c.x + (sx > 0)) * g.resolution - o.x()) / dx : inf;
  double ty = sy ? (g.origin.y() + (c.y + (sy > 0)) * g.resolution - o.y()) / dy : inf;
  const double dtx = sx ? g.resolution / std::abs(dx) : inf, dty = sy ? g.resolution / std::abs(dy) : inf;
  for (;;) {
    const double t = std::min(tx, ty);
    if (t > max_range) return std::nullopt;
    if (tx <= ty) {
      c.x += sx;
      tx += dtx;
    } else {
      c.y += sy;
      ty += dty;
    }
    if (!g.contains(c)) return std::nullopt;
    if (!truth.is_free(c)) return TruthHit{t, c};
  }
}

/// A 360-beam (by default) scan over 2 pi from pose; beams that hit nothing within range_max are +inf.
inline LaserScan simulate_scan(const OccupancyGrid& truth, const Pose2& pose, int beams = 360, double range_max = 3.5,
                               double range_min = 0.12) {
  LaserScan scan;
  scan.angle_min = 0.0;
  scan.angle_increment = 2.0 * M_PI / beams;
  scan.range_min = range_min;
  scan.range_max = range_max;
  scan.ranges.resize(beams);
  for (int i = 0; i < beams; ++i) {
    const auto hit = cast_ray(truth, pose.position(), pose.yaw + scan.angle(i), range_max);
    scan.ranges[i] = hit ? static_cast<float>(hit->range) : LaserScan::kNoHit;
  }
  return scan;
}

/// A one-beam scan (robot-frame angle in radians, range in metres or kNoHit).
inline LaserScan single_beam(double angle, float range, double range_max = 3.5, double range_min = 0.12) {
  LaserScan scan;
  scan.angle_min = angle;
  scan.angle_increment = 0.0;
  scan.range_min = range_min;
  scan.range_max = range_max;
  scan.ranges = {range};
  return scan;
}

/// `count` poses evenly spaced along a breadth-first path from the free cell nearest the grid
/// centre to the cell farthest from it, keeping `clearance` cells from anything not free.
inline std::vector<Pose2> path_poses(const OccupancyGrid& truth, int count, int clearance) {
  const GridGeometry& g = truth.geometry;
  std::vector<char> clear(g.size(), 0);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      bool ok = true;
      for (int dy = -clearance; dy <= clearance && ok; ++dy)
        for (int dx = -clearance; dx <= clearance && ok; ++dx) {
          const Cell n{x + dx, y + dy};
          ok = g.contains(n) && truth.is_free(n);
        }
      clear[g.index({x, y})] = ok;
    }
  long best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!clear[i]) continue;
    const Cell c = g.cell(i);
    const double d = std::hypot(c.x - g.width / 2.0, c.y - g.height / 2.0);
    if (d < best_d) best_d = d, best = static_cast<long>(i);
  }
  if (best < 0) return {};
  std::vector<long> parent(g.size(), -2);
  std::queue<long> open;
  open.push(best);
  parent[best] = -1;
  long last = best;
  while (!open.empty()) {
    last = open.front();
    open.pop();
    const Cell c = g.cell(static_cast<std::size_t>(last));
    const Cell next[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
    for (const Cell& n : next) {
      if (!g.contains(n)) continue;
      const long j = static_cast<long>(g.index(n));
      if (!clear[j] || parent[j] != -2) continue;
      parent[j] = last;
      open.push(j);
    }
  }
  std::vector<Vec2> path;
  for (long i = last; i >= 0; i = parent[i]) path.push_back(g.center(g.cell(static_cast<std::size_t>(i))));
  std::reverse(path.begin(), path.end());
  std::vector<Pose2> poses;
  for (int k = 0; k < count; ++k) {
    const std::size_t i = count > 1 ? (path.size() - 1) * k / (count - 1) : 0;
    const std::size_t j = std::min(i + 1, path.size() - 1);
    const Vec2 d = path[j] - path[i];
    const double yaw = (j == i) ? 0.0 : std::atan2(d.y(), d.x());
    // Off-centre positions and odd yaws keep beams away from exact cell corners.
    poses.push_back({path[i].x() + 0.013 * g.resolution, path[i].y() + 0.021 * g.resolution, yaw + 0.0123});
  }
  return poses;
}

/// The folder of the shared ROS maps, or empty when it is not available.
inline std::string shared_maps_dir() {
  return shared_maps();
}

}  // namespace fhdrl::test
