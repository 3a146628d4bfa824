#include <fhdrl/control/collision_checker.hpp>
#include <fhdrl/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace fhdrl {

void CollisionCheckConfig::validate() const {
  require(std::isfinite(robot_radius) && robot_radius > 0.0, "CollisionCheckConfig.robot_radius", "finite and > 0",
          robot_radius);
  require(std::isfinite(footprint_length) && footprint_length >= 0.0, "CollisionCheckConfig.footprint_length",
          "finite and >= 0", footprint_length);
  require(std::isfinite(footprint_width) && footprint_width >= 0.0, "CollisionCheckConfig.footprint_width",
          "finite and >= 0", footprint_width);
  require(std::isfinite(contact_margin) && contact_margin >= 0.0 && contact_margin <= 0.5,
          "CollisionCheckConfig.contact_margin", "in [0, 0.5] metres", contact_margin);
}

namespace {

// Steps a turn of `angle` rad into pieces of at most 0.05 rad: the footprint's corner (0.21 m out)
// then moves about 1 cm per piece, half the contact margin.
int turn_steps(double angle) { return std::max(1, static_cast<int>(std::ceil(std::abs(angle) / 0.05))); }

}  // namespace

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

double CollisionChecker::footprint_clearance(const Costmap& costmap, const Pose2& pose) const {
  return footprint_separation(costmap, pose, config_.contact_margin);
}

double CollisionChecker::footprint_separation(const Costmap& costmap, const Pose2& pose, double cap) const {
  if (config_.footprint_length <= 0.0 || config_.footprint_width <= 0.0) return cap;
  const GridGeometry& geo = costmap.geometry;
  const double hx = 0.5 * config_.footprint_length, hy = 0.5 * config_.footprint_width;
  const double reach = std::hypot(hx, hy) + cap;
  const Vec2 p = pose.position();
  const Cell lo = geo.cell_of(p - Vec2(reach, reach));
  const Cell hi = geo.cell_of(p + Vec2(reach, reach));
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double res = geo.resolution, half = 0.5 * res;
  // Box2D's test (b2CollidePolygons): the largest separation of the two boxes along any of their
  // face normals, against the skins. Along the axes of either box it is at most the Euclidean gap,
  // less where two corners meet at an angle (stdr_hospital_section fh-td3 seed 1: a 2.45 cm gap
  // between corners, 1.7 cm along the robot's axes, counted as a contact).
  const double axes[4][2] = {{c, s}, {-s, c}, {1.0, 0.0}, {0.0, 1.0}};
  double extent[4];  // the rectangle's half-extent along each axis
  for (int a = 0; a < 4; ++a)
    extent[a] = hx * std::abs(axes[a][0] * c + axes[a][1] * s) + hy * std::abs(-axes[a][0] * s + axes[a][1] * c);
  double best = cap;
  for (int y = std::max(lo.y, 0); y <= std::min(hi.y, geo.height - 1); ++y) {
    for (int x = std::max(lo.x, 0); x <= std::min(hi.x, geo.width - 1); ++x) {
      if (costmap.at({x, y}) != Costmap::kLethal) continue;
      const double dx = geo.origin.x() + (x + 0.5) * res - p.x(), dy = geo.origin.y() + (y + 0.5) * res - p.y();
      double separation = -1e9;
      for (int a = 0; a < 4; ++a) {
        const double along = std::abs(axes[a][0] * dx + axes[a][1] * dy);
        const double cell_extent = half * (std::abs(axes[a][0]) + std::abs(axes[a][1]));
        separation = std::max(separation, along - extent[a] - cell_extent);
      }
      best = std::min(best, std::max(separation, 0.0));
      if (best <= 0.0) return 0.0;
    }
  }
  return best;
}

bool CollisionChecker::in_collision(const Costmap& costmap, const Pose2& pose) const {
  return in_collision(costmap, pose.position()) || footprint_clearance(costmap, pose) < config_.contact_margin;
}

bool CollisionChecker::rotation_collides(const Costmap& costmap, const Pose2& start, double angle) const {
  if (config_.footprint_length <= 0.0 || config_.footprint_width <= 0.0 || angle == 0.0) return false;
  const double floor = clearance_floor(footprint_clearance(costmap, start));
  const int steps = turn_steps(angle);
  Pose2 pose = start;
  for (int k = 1; k <= steps; ++k) {
    pose.yaw = start.yaw + angle * k / steps;
    if (footprint_clearance(costmap, pose) < floor) return true;
  }
  return false;
}

bool CollisionChecker::trajectory_collides(const Costmap& costmap, const Pose2& start, const Twist& command,
                                           double duration_s, double max_distance_m) const {
  const double speed = std::abs(command.v);
  if (duration_s <= 0.0) return false;
  // A disc turning in place sweeps nothing new; the rectangle does.
  if (speed < 1e-9) return rotation_collides(costmap, start, command.omega * duration_s);
  if (max_distance_m <= 0.0) return false;
  const double duration = std::min(duration_s, max_distance_m / speed);
  const double res = costmap.geometry.resolution;
  // Steps of at most half a cell of travel and 0.1 rad of turn, so no lethal cell is skipped.
  const int steps = std::max(
      1, std::max(static_cast<int>(std::ceil(speed * duration / (0.5 * res))), turn_steps(command.omega * duration)));
  const double h = duration / steps;
  const Vec2 p0 = start.position();
  const bool start_collides = in_collision(costmap, p0);
  const double start_clearance = start_collides ? clearance(costmap, p0) : 0.0;
  const double footprint_floor = clearance_floor(footprint_clearance(costmap, start));
  Pose2 pose = start;
  for (int k = 0; k < steps; ++k) {
    // Midpoint heading integrates an arc exactly enough at these step sizes.
    const double mid_yaw = pose.yaw + 0.5 * command.omega * h;
    pose.x += command.v * h * std::cos(mid_yaw);
    pose.y += command.v * h * std::sin(mid_yaw);
    pose.yaw += command.omega * h;
    const Vec2 p = pose.position();
    if (footprint_clearance(costmap, pose) < footprint_floor) return true;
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

bool CollisionChecker::stopping_collides(const Costmap& costmap, const Pose2& start, const Twist& velocity,
                                         const Twist& command, double period_s, double step_s, double accel_v,
                                         double accel_omega) const {
  if (config_.footprint_length <= 0.0 || config_.footprint_width <= 0.0 || !(step_s > 0.0)) return false;
  const double margin = config_.contact_margin;
  // Separations are measured up to this much beyond the margin, which is then the budget of
  // motion before the next test.
  constexpr double kLook = 0.05;
  const double cap = margin + kLook;
  // How fast the separation can shrink: a point of the box moves at most |v| + r |omega| (r its
  // corners' radius), and the robot's own face normals turn with it, sweeping the projection of a
  // cell up to cap + a cell's half diagonal beyond the corners.
  const double lever = std::hypot(0.5 * config_.footprint_length, 0.5 * config_.footprint_width) + cap +
                       costmap.geometry.resolution;
  const double start_separation = footprint_separation(costmap, start, cap);
  const double floor = clearance_floor(start_separation);
  const double dv = accel_v * step_s, dw = accel_omega * step_s;
  // The command's steps, then as many as braking can take (each step takes dv and dw off).
  const int command_steps = std::max(0, static_cast<int>(std::lround(period_s / step_s)));
  const double brake_s = (std::abs(velocity.v) + std::abs(command.v)) / accel_v +
                         (std::abs(velocity.omega) + std::abs(command.omega)) / accel_omega;
  const int max_steps = command_steps + static_cast<int>(std::ceil(brake_s / step_s)) + 1;
  // Poses at the simulator's steps, as Box2D tests contacts; each one is tested once the motion
  // since the last test may have used up the separation beyond the margin found there.
  Twist now = velocity;
  Pose2 pose = start;
  double budget = start_separation - floor;
  for (int k = 0; k < max_steps; ++k) {
    now = ramp_towards(now, k < command_steps ? command : Twist{}, dv, dw);
    const bool stopped = k >= command_steps && now.v == 0.0 && now.omega == 0.0;
    const double mid_yaw = pose.yaw + 0.5 * now.omega * step_s;
    pose.x += now.v * step_s * std::cos(mid_yaw);
    pose.y += now.v * step_s * std::sin(mid_yaw);
    pose.yaw += now.omega * step_s;
    budget -= (std::abs(now.v) + lever * std::abs(now.omega)) * step_s;
    if (budget < 0.0) {
      const double separation = footprint_separation(costmap, pose, cap);
      if (separation < floor) return true;
      budget = separation - floor;
    }
    if (stopped) break;
  }
  return false;
}

namespace {

// cos and sin of every beam's angle for one scan layout (first angle, increment, beam count),
// computed once per thread and kept while the layout stays the same: the values std::cos and
// std::sin of scan.angle(i) give, without 360 of each at every control step.
struct BeamDirections {
  double angle_min = std::numeric_limits<double>::quiet_NaN();
  double angle_increment = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> cos, sin;
};

const BeamDirections& beam_directions(const LaserScan& scan) {
  thread_local BeamDirections d;
  if (d.cos.size() != scan.size() || d.angle_min != scan.angle_min || d.angle_increment != scan.angle_increment) {
    d.angle_min = scan.angle_min;
    d.angle_increment = scan.angle_increment;
    d.cos.resize(scan.size());
    d.sin.resize(scan.size());
    for (std::size_t i = 0; i < scan.size(); ++i) {
      d.cos[i] = std::cos(scan.angle(i));
      d.sin[i] = std::sin(scan.angle(i));
    }
  }
  return d;
}

}  // namespace

bool scan_blocks_motion(const LaserScan& scan, double direction, double robot_radius, double distance_m) {
  const double reach = robot_radius + distance_m;
  const BeamDirections& beam = beam_directions(scan);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float r = scan.ranges[i];
    if (!LaserScan::is_hit(r) || r < scan.range_min) continue;
    const double x = r * beam.cos[i] * (direction < 0.0 ? -1.0 : 1.0);
    const double y = r * beam.sin[i];
    if (x > 0.0 && x <= reach && std::abs(y) <= robot_radius) return true;
  }
  return false;
}

}  // namespace fhdrl
