#include <fhdrl/control/regulated_pure_pursuit.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/planning/path_utils.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace fhdrl {

namespace {

void require_positive(double v, const char* field) {
  require(std::isfinite(v) && v > 0.0, std::string("RppConfig.") + field, "finite and > 0", v);
}
void require_non_negative(double v, const char* field) {
  require(std::isfinite(v) && v >= 0.0, std::string("RppConfig.") + field, "finite and >= 0", v);
}

}  // namespace

void RppConfig::validate() const {
  require_positive(max_linear_vel, "max_linear_vel");
  require_positive(max_angular_vel, "max_angular_vel");
  require_positive(max_linear_accel, "max_linear_accel");
  require_positive(max_angular_accel, "max_angular_accel");
  require_positive(lookahead_dist, "lookahead_dist");
  require_positive(lookahead_time, "lookahead_time");
  require_positive(min_lookahead_dist, "min_lookahead_dist");
  require_positive(max_lookahead_dist, "max_lookahead_dist");
  require(max_lookahead_dist >= min_lookahead_dist, "RppConfig.max_lookahead_dist", ">= min_lookahead_dist",
          max_lookahead_dist);
  require(std::isfinite(rotate_to_heading_min_angle) && rotate_to_heading_min_angle > 0.0 &&
              rotate_to_heading_min_angle < M_PI,
          "RppConfig.rotate_to_heading_min_angle", "in (0, pi)", rotate_to_heading_min_angle);
  require_positive(rotate_to_heading_angular_vel, "rotate_to_heading_angular_vel");
  require_non_negative(regulated_linear_scaling_min_radius, "regulated_linear_scaling_min_radius");
  require_non_negative(regulated_linear_scaling_min_speed, "regulated_linear_scaling_min_speed");
  require_non_negative(inscribed_radius, "inscribed_radius");
  require_positive(inflation_cost_scaling_factor, "inflation_cost_scaling_factor");
  require_positive(cost_scaling_dist, "cost_scaling_dist");
  require_positive(cost_scaling_gain, "cost_scaling_gain");
  require_positive(approach_velocity_scaling_dist, "approach_velocity_scaling_dist");
  require_non_negative(min_approach_linear_velocity, "min_approach_linear_velocity");
  require_positive(goal_tolerance, "goal_tolerance");
  // A goal counted reached from metres away ends runs "completed" with the map unexplored.
  require(goal_tolerance <= kMaxGoalTolerance, "controller.goal_tolerance", "<= 2 metres", goal_tolerance);
  require_positive(max_allowed_time_to_collision, "max_allowed_time_to_collision");
  require_non_negative(scan_stop_distance, "scan_stop_distance");
  collision.validate();
}

RegulatedPurePursuit::RegulatedPurePursuit(const RppConfig& config)
    : config_((config.validate(), config)), checker_(config.collision) {}

void RegulatedPurePursuit::set_path(const Path& path) {
  path_ = path;
  arc_.resize(path_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < path_.size(); ++i) {
    if (i > 0) s += (path_[i] - path_[i - 1]).norm();
    arc_[i] = s;
  }
  progress_ = 0;
  rotating_ = false;
}

void RegulatedPurePursuit::reset() {
  path_.clear();
  arc_.clear();
  progress_ = 0;
  rotating_ = false;
}

double RegulatedPurePursuit::cost_regulated_speed(const Costmap& costmap, const Vec2& p, double speed) const {
  const Cell c = costmap.geometry.cell_of(p);
  if (!costmap.geometry.contains(c)) return speed;
  const std::uint8_t cost = costmap.at(c);
  if (cost == Costmap::kFreeSpace || cost == Costmap::kNoInformation) return speed;
  // Inverts Nav2's inflation decay cost = 252 * exp(-k (d - r_inscribed)) to recover the obstacle distance.
  const double distance = cost >= Costmap::kInscribed
                              ? config_.inscribed_radius
                              : config_.inscribed_radius - std::log(cost / static_cast<double>(Costmap::kMaxInflated)) / config_.inflation_cost_scaling_factor;
  if (distance >= config_.cost_scaling_dist) return speed;
  return speed * config_.cost_scaling_gain * distance / config_.cost_scaling_dist;
}

Twist RegulatedPurePursuit::rotate_to_heading(double heading_error, double end_error, const Twist& now,
                                              double dt) const {
  const double dv = config_.max_linear_accel * dt;
  const double dw = config_.max_angular_accel * dt;
  // Brake so the spin ends near end_error instead of overshooting past it.
  const double excess = std::abs(heading_error) - end_error;
  const double w_target = std::copysign(
      std::min(config_.rotate_to_heading_angular_vel, std::sqrt(2.0 * config_.max_angular_accel * excess)),
      heading_error);
  return {std::clamp(0.0, now.v - dv, now.v + dv), std::clamp(w_target, now.omega - dw, now.omega + dw)};
}

double RegulatedPurePursuit::regulated_speed(double curvature, const PathProjection& proj, const ControlInput& in) const {
  const double v_max = config_.max_linear_vel;
  double regulated = v_max;
  if (std::abs(curvature) > 1e-9) {
    const double radius = 1.0 / std::abs(curvature);
    if (radius < config_.regulated_linear_scaling_min_radius)
      regulated = std::min(regulated, v_max * radius / config_.regulated_linear_scaling_min_radius);
  }
  if (config_.use_cost_regulated_linear_velocity_scaling && in.costmap != nullptr)
    regulated = std::min(regulated, cost_regulated_speed(*in.costmap, in.pose.position(), v_max));
  double v_target = std::max(regulated, std::min(config_.regulated_linear_scaling_min_speed, v_max));

  const std::size_t seg = std::min(proj.segment, path_.size() - 1);
  const double along = seg + 1 < path_.size() ? arc_[seg] + proj.t * (arc_[seg + 1] - arc_[seg]) : arc_.back();
  const double remaining = arc_.back() - along;
  if (remaining < config_.approach_velocity_scaling_dist) {
    const double approach = std::max(v_target * remaining / config_.approach_velocity_scaling_dist,
                                     config_.min_approach_linear_velocity);
    v_target = std::min(v_target, approach);
  }
  // Keep the arc's curvature when the turn rate saturates, by slowing down instead.
  if (std::abs(curvature) * v_target > config_.max_angular_vel) v_target = config_.max_angular_vel / std::abs(curvature);
  return v_target;
}

bool RegulatedPurePursuit::motion_blocked(const ControlInput& in, const Twist& cmd, double carrot_dist) const {
  if (std::abs(cmd.v) <= 1e-9) return false;
  if (in.costmap != nullptr) {
    const double horizon = std::max(std::min(std::abs(cmd.v) * config_.max_allowed_time_to_collision, carrot_dist),
                                    2.0 * std::abs(cmd.v) * in.dt);
    if (checker_.trajectory_collides(*in.costmap, in.pose, cmd, config_.max_allowed_time_to_collision, horizon))
      return true;
  }
  return in.scan != nullptr &&
         scan_blocks_motion(*in.scan, cmd.v, config_.collision.robot_radius, config_.scan_stop_distance);
}

ControlOutput RegulatedPurePursuit::compute(const ControlInput& in) {
  require(std::isfinite(in.dt) && in.dt > 0.0, "ControlInput.dt", "finite and > 0", in.dt);
  ControlOutput out;
  if (path_.empty()) {
    out.status = ControlOutput::Status::Blocked;  // nothing to follow: the caller must plan first
    return out;
  }
  const Vec2 p = in.pose.position();
  if ((path_.back() - p).norm() < config_.goal_tolerance) {
    rotating_ = false;
    out.status = ControlOutput::Status::GoalReached;
    return out;
  }

  // Only look a bounded arc ahead of the last match, so a path that doubles back is not short-cut.
  const double span = 2.0 * config_.max_lookahead_dist + 0.5;
  const std::size_t window_end =
      static_cast<std::size_t>(std::upper_bound(arc_.begin(), arc_.end(), arc_[progress_] + span) - arc_.begin());
  const std::size_t window = std::max<std::size_t>(1, window_end - progress_);
  const PathProjection proj = project_onto_path(path_, p, progress_, window);
  progress_ = proj.segment;

  const double lookahead =
      config_.use_velocity_scaled_lookahead
          ? std::clamp(std::abs(in.velocity.v) * config_.lookahead_time, config_.min_lookahead_dist,
                       config_.max_lookahead_dist)
          : config_.lookahead_dist;
  const CarrotPoint carrot = carrot_point(path_, p, lookahead, progress_, window);
  last_carrot_ = carrot.point;
  const Vec2 d = carrot.point - p;
  const double cos_yaw = std::cos(in.pose.yaw), sin_yaw = std::sin(in.pose.yaw);
  const double cx = cos_yaw * d.x() + sin_yaw * d.y();
  const double cy = -sin_yaw * d.x() + cos_yaw * d.y();
  const double carrot_dist2 = cx * cx + cy * cy;
  const double heading_error = std::atan2(cy, cx);

  Twist cmd;
  rotating_ = config_.use_rotate_to_heading && std::abs(heading_error) > config_.rotate_to_heading_min_angle;
  if (rotating_) {
    // The box's corners sweep beyond the disc when it turns on the spot: check the turn to the carrot.
    if (in.costmap != nullptr && checker_.rotation_collides(*in.costmap, in.pose, heading_error)) {
      out.status = ControlOutput::Status::Blocked;
      return out;
    }
    cmd = rotate_to_heading(heading_error, config_.rotate_to_heading_min_angle, in.velocity, in.dt);
  } else {
    const double curvature = carrot_dist2 > 1e-12 ? 2.0 * cy / carrot_dist2 : 0.0;
    const double dv = config_.max_linear_accel * in.dt;
    const double dw = config_.max_angular_accel * in.dt;
    cmd.v = std::clamp(regulated_speed(curvature, proj, in), in.velocity.v - dv, in.velocity.v + dv);
    cmd.omega = std::clamp(cmd.v * curvature, in.velocity.omega - dw, in.velocity.omega + dw);
  }
  cmd.v = std::clamp(cmd.v, -config_.max_linear_vel, config_.max_linear_vel);
  cmd.omega = std::clamp(cmd.omega, -config_.max_angular_vel, config_.max_angular_vel);
  if (motion_blocked(in, cmd, std::sqrt(carrot_dist2))) {
    // Below the spin threshold the robot would otherwise stay put for good: its first, barely
    // curved step off a standstill runs along the old heading into what it faces, and being still it
    // never gets a better heading. Turning to face the carrot (when the box can turn there) takes the
    // arc off the obstacle; only a robot that already faces the carrot is truly blocked.
    if (!rotating_ && std::abs(heading_error) > kAlignedHeading &&
        (in.costmap == nullptr || !checker_.rotation_collides(*in.costmap, in.pose, heading_error))) {
      out.command = rotate_to_heading(heading_error, 0.0, in.velocity, in.dt);  // ends facing the carrot
      out.status = ControlOutput::Status::Running;
      return out;
    }
    out.status = ControlOutput::Status::Blocked;  // an emergency stop, not rate-limited
    return out;
  }
  out.command = cmd;
  out.status = ControlOutput::Status::Running;
  return out;
}

}  // namespace fhdrl
