#include <fhdrl/control/dynamic_shield.hpp>
#include <fhdrl/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fhdrl {

void DynamicShieldConfig::validate() const {
  require(std::isfinite(horizon_s) && horizon_s > 0.0, "dynamic_shield.horizon_s", "> 0 seconds", horizon_s);
  require(std::isfinite(time_step) && time_step > 0.0 && time_step <= horizon_s, "dynamic_shield.time_step",
          "in (0, horizon_s] seconds", time_step);
  require(std::isfinite(robot_radius) && robot_radius > 0.0, "dynamic_shield.robot_radius", "> 0 metres",
          robot_radius);
  require(std::isfinite(margin) && margin >= 0.0, "dynamic_shield.margin", ">= 0 metres", margin);
  require(std::isfinite(static_margin) && static_margin >= 0.0, "dynamic_shield.static_margin", ">= 0 metres",
          static_margin);
  require(std::isfinite(static_range) && static_range >= 0.0, "dynamic_shield.static_range", ">= 0 metres",
          static_range);
  require(speed_steps >= 1 && speed_steps <= 20, "dynamic_shield.speed_steps", "in [1, 20]", speed_steps);
  require(reverse_steps >= 0 && reverse_steps <= 20, "dynamic_shield.reverse_steps", "in [0, 20]", reverse_steps);
  require(std::isfinite(max_reverse_v) && max_reverse_v >= 0.0, "dynamic_shield.max_reverse_v", ">= 0 m/s",
          max_reverse_v);
  require(omega_steps >= 1 && omega_steps <= 20, "dynamic_shield.omega_steps", "in [1, 20]", omega_steps);
  tracker.validate();
}

namespace {

const DynamicShieldConfig& validated(const DynamicShieldConfig& c) {
  c.validate();
  return c;
}

constexpr double kNever = std::numeric_limits<double>::infinity();

}  // namespace

CommandLimits command_limits(const PolicyObservationConfig& observation) {
  return {observation.max_v, observation.max_reverse_v, observation.max_omega};
}

std::vector<Twist> room_making_commands(const Pose2& pose, const std::vector<TrackedObstacle>& tracks,
                                        double robot_radius, double gap, double speed) {
  const TrackedObstacle* nearest = nullptr;
  double nearest_gap = gap;
  for (const TrackedObstacle& o : tracks) {
    if (o.missed > 0) continue;  // not in the last scan
    const double g = (o.position - pose.position()).norm() - robot_radius - o.radius;
    if (g < nearest_gap) {
      nearest_gap = g;
      nearest = &o;
    }
  }
  if (nearest == nullptr) return {};
  constexpr double kBesideM = 0.05;
  const double ahead = Vec2(std::cos(pose.yaw), std::sin(pose.yaw)).dot(nearest->position - pose.position());
  const Twist away{ahead > 0.0 ? -speed : speed, 0.0};
  if (std::abs(ahead) >= kBesideM) return {away};
  return {away, Twist{-away.v, 0.0}};
}

DynamicShield::DynamicShield(const DynamicShieldConfig& config, const CommandLimits& limits)
    : config_(validated(config)), limits_(limits), tracker_(config_.tracker) {
  require(std::isfinite(limits.max_v) && limits.max_v > 0.0, "command_limits.max_v", "> 0 m/s", limits.max_v);
  require(std::isfinite(limits.max_reverse_v) && limits.max_reverse_v >= 0.0, "command_limits.max_reverse_v",
          ">= 0 m/s", limits.max_reverse_v);
  require(std::isfinite(limits.max_omega) && limits.max_omega > 0.0, "command_limits.max_omega", "> 0 rad/s",
          limits.max_omega);
  limits_.max_reverse_v = std::max(limits.max_reverse_v, config_.max_reverse_v);
}

void DynamicShield::reset() {
  tracker_.reset();
  moving_.clear();
  static_points_.clear();
  intervened_ = false;
}

void DynamicShield::observe(const LaserScan& scan, const Pose2& sensor_pose, double time) {
  if (!config_.enabled) return;  // filter() passes every command through anyway
  tracker_.update(scan, sensor_pose, time);
  moving_.clear();
  for (const TrackedObstacle& t : tracker_.tracks())
    if (tracker_.is_moving(t)) moving_.push_back(t);
  static_points_.clear();
  const auto& moving_beams = tracker_.moving_beams();
  const auto& points = tracker_.points();  // the tracker has put every return in the map frame
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float r = scan.ranges[i];
    if (!LaserScan::is_hit(r) || r < scan.range_min || r > config_.static_range || moving_beams[i]) continue;
    static_points_.push_back(points[i]);
  }
}

double DynamicShield::time_to_contact(const Twist& command, const Pose2& pose, bool with_static) const {
  const double dt = config_.time_step;
  const double static_reach = config_.robot_radius + config_.static_margin;
  Pose2 p = pose;
  for (int k = 0;; ++k) {
    const double t = k * dt;
    if (t > config_.horizon_s + 1e-9) return kNever;
    for (const TrackedObstacle& o : moving_) {
      const Vec2 q = o.position + o.velocity * t;
      if ((q - p.position()).norm() < config_.robot_radius + o.radius + config_.margin) return t;
    }
    // A return already within reach at t = 0 is where the policy's own caution applies.
    if (with_static && k > 0)
      for (const Vec2& q : static_points_)
        if ((q - p.position()).norm() < static_reach) return t;
    // Exact unicycle motion over one step.
    if (std::abs(command.omega) < 1e-9) {
      p.x += command.v * dt * std::cos(p.yaw);
      p.y += command.v * dt * std::sin(p.yaw);
    } else {
      const double r = command.v / command.omega, yaw = p.yaw + command.omega * dt;
      p.x += r * (std::sin(yaw) - std::sin(p.yaw));
      p.y -= r * (std::cos(yaw) - std::cos(p.yaw));
      p.yaw = yaw;
    }
  }
}

Twist DynamicShield::filter(const Twist& policy, const Pose2& pose) {
  intervened_ = false;
  if (!config_.enabled || moving_.empty() || time_to_contact(policy, pose, false) == kNever) return policy;
  const double policy_time = time_to_contact(policy, pose, true);
  // The latest first contact wins; among equals, the smallest change to the policy's command.
  Twist best = policy;
  double best_time = -1.0, best_change = 0.0;
  for (int iv = limits_.max_reverse_v > 0.0 ? -config_.reverse_steps : 0; iv <= config_.speed_steps; ++iv) {
    const double v = iv >= 0 ? limits_.max_v * iv / config_.speed_steps
                             : limits_.max_reverse_v * iv / config_.reverse_steps;
    for (int iw = -config_.omega_steps; iw <= config_.omega_steps; ++iw) {
      const Twist c{v, limits_.max_omega * iw / config_.omega_steps};
      const double t = time_to_contact(c, pose, true);
      const double change = std::hypot((c.v - policy.v) / limits_.max_v, (c.omega - policy.omega) / limits_.max_omega);
      if (t > best_time || (t == best_time && change < best_change)) {
        best = c;
        best_time = t;
        best_change = change;
      }
    }
  }
  intervened_ = best_time > policy_time;
  return intervened_ ? best : policy;
}

}  // namespace fhdrl
