#include <fhdrl/control/collision_checker.hpp>
#include <fhdrl/core/error.hpp>

#include <algorithm>
#include <cmath>

namespace fhdrl {

void CollisionCheckConfig::validate() const {
  require(std::isfinite(robot_radius) && robot_radius > 0.0, "CollisionCheckConfig.robot_radius", "finite and > 0",
          robot_radius);
}

CollisionChecker::CollisionChecker(const CollisionCheckConfig& config) : config_(config) { config_.validate(); }

double CollisionChecker::clearance(const Costmap& costmap, const Vec2& p) const {
  const GridGeometry& geo = costmap.geometry;
  const double r = config_.robot_radius;
  const Cell lo = geo.cell_of(p - Vec2(r, r));
  const Cell hi = geo.cell_of(p + Vec2(r, r));
  double best = r;
  for (int y = std::max(lo.y, 0); y <= std::min(hi.y, geo.height - 1); ++y) {
    for (int x = std::max(lo.x, 0); x <= std::min(hi.x, geo.width - 1); ++x) {
      if (costmap.at({x, y}) != Costmap::kLethal) continue;
      const double x0 = geo.origin.x() + x * geo.resolution;
      const double y0 = geo.origin.y() + y * geo.resolution;
      const double dx = std::max({x0 - p.x(), 0.0, p.x() - (x0 + geo.resolution)});
      const double dy = std::max({y0 - p.y(), 0.0, p.y() - (y0 + geo.resolution)});
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

bool CollisionChecker::in_collision(const Costmap& costmap, const Vec2& p) const {
  const Cell c = costmap.geometry.cell_of(p);
  if (!costmap.geometry.contains(c)) return config_.unknown_is_obstacle;
  const std::uint8_t v = costmap.at(c);
  if (v == Costmap::kNoInformation) {
    if (config_.unknown_is_obstacle) return true;
  } else if (v >= Costmap::kInscribed) {
    return true;
  }
  return clearance(costmap, p) < config_.robot_radius;
}

bool CollisionChecker::trajectory_collides(const Costmap& costmap, const Pose2& start, const Twist& command,
                                           double duration_s, double max_distance_m) const {
  const double speed = std::abs(command.v);
  // A disc turning in place sweeps nothing new.
  if (speed < 1e-9 || duration_s <= 0.0 || max_distance_m <= 0.0) return false;
  const double duration = std::min(duration_s, max_distance_m / speed);
  const double res = costmap.geometry.resolution;
  // Steps of at most half a cell of travel and 0.1 rad of turn, so no lethal cell is skipped.
  const int steps = std::max(
      1, static_cast<int>(std::ceil(std::max(speed * duration / (0.5 * res), std::abs(command.omega) * duration / 0.1))));
  const double h = duration / steps;
  const Vec2 p0 = start.position();
  const bool start_collides = in_collision(costmap, p0);
  const double start_clearance = start_collides ? clearance(costmap, p0) : 0.0;
  Pose2 pose = start;
  for (int k = 0; k < steps; ++k) {
    // Midpoint heading integrates an arc exactly enough at these step sizes.
    const double mid_yaw = pose.yaw + 0.5 * command.omega * h;
    pose.x += command.v * h * std::cos(mid_yaw);
    pose.y += command.v * h * std::sin(mid_yaw);
    pose.yaw += command.omega * h;
    const Vec2 p = pose.position();
    if (!start_collides) {
      if (in_collision(costmap, p)) return true;
      continue;
    }
    const Cell c = costmap.geometry.cell_of(p);
    if (costmap.geometry.contains(c) && costmap.at(c) == Costmap::kLethal) return true;
    if (clearance(costmap, p) < start_clearance - 1e-9) return true;
  }
  return false;
}

bool scan_blocks_motion(const LaserScan& scan, double direction, double robot_radius, double distance_m) {
  const double reach = robot_radius + distance_m;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float r = scan.ranges[i];
    if (!LaserScan::is_hit(r) || r < scan.range_min) continue;
    const double a = scan.angle(i);
    const double x = r * std::cos(a) * (direction < 0.0 ? -1.0 : 1.0);
    const double y = r * std::sin(a);
    if (x > 0.0 && x <= reach && std::abs(y) <= robot_radius) return true;
  }
  return false;
}

}  // namespace fhdrl
