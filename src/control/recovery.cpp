#include <fhdrl/control/recovery.hpp>
#include <fhdrl/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

namespace fhdrl {
namespace {

// Done once within `tolerance` of the target, Failed once past the timeout, empty while running.
std::optional<RecoveryOutput::Status> end_status(double remaining, double tolerance, double elapsed, double timeout) {
  if (remaining <= tolerance) return RecoveryOutput::Status::Done;
  if (elapsed > timeout) return RecoveryOutput::Status::Failed;
  return std::nullopt;
}

}  // namespace

RecoveryBehavior::~RecoveryBehavior() = default;

void SpinConfig::validate() const {
  require(std::isfinite(angle) && angle != 0.0, "SpinConfig.angle", "finite and non-zero", angle);
  require(std::isfinite(max_angular_vel) && max_angular_vel > 0.0, "SpinConfig.max_angular_vel", "finite and > 0",
          max_angular_vel);
  require(std::isfinite(min_angular_vel) && min_angular_vel > 0.0 && min_angular_vel <= max_angular_vel,
          "SpinConfig.min_angular_vel", "in (0, max_angular_vel]", min_angular_vel);
  require(std::isfinite(angular_accel) && angular_accel > 0.0, "SpinConfig.angular_accel", "finite and > 0",
          angular_accel);
  require(std::isfinite(tolerance) && tolerance > 0.0, "SpinConfig.tolerance", "finite and > 0", tolerance);
  require(timeout_s > 0.0, "SpinConfig.timeout_s", "> 0", timeout_s);
  collision.validate();
}

Spin::Spin(const SpinConfig& config) : config_((config.validate(), config)), checker_(config.collision) {}

void Spin::reset() {
  started_ = false;
  turned_ = 0.0;
}

RecoveryOutput Spin::update(const ControlInput& in) {
  if (!started_) {
    started_ = true;
    start_time_ = in.time;
    last_yaw_ = in.pose.yaw;
    turned_ = 0.0;
  } else {
    // Summing wrapped increments counts full turns that the yaw itself forgets.
    turned_ += wrap_angle(in.pose.yaw - last_yaw_);
    last_yaw_ = in.pose.yaw;
  }
  RecoveryOutput out;
  const double sign = config_.angle > 0.0 ? 1.0 : -1.0;
  const double remaining = std::abs(config_.angle) - sign * turned_;
  if (const auto end = end_status(remaining, config_.tolerance, in.time - start_time_, config_.timeout_s)) {
    out.status = *end;
    return out;
  }
  if (in.costmap != nullptr && checker_.rotation_collides(*in.costmap, in.pose, sign * remaining)) {
    out.status = RecoveryOutput::Status::Failed;
    return out;
  }
  // Brake on a constant-deceleration profile so the turn stops at the target rather than past it.
  const double speed = std::clamp(std::sqrt(2.0 * config_.angular_accel * remaining), config_.min_angular_vel,
                                  config_.max_angular_vel);
  const double dw = config_.angular_accel * std::max(in.dt, 0.0);
  out.command.omega = std::clamp(sign * speed, in.velocity.omega - dw, in.velocity.omega + dw);
  return out;
}

void BackUpConfig::validate() const {
  require(std::isfinite(distance) && distance > 0.0, "BackUpConfig.distance", "finite and > 0", distance);
  require(std::isfinite(speed) && speed > 0.0, "BackUpConfig.speed", "finite and > 0", speed);
  require(std::isfinite(linear_accel) && linear_accel > 0.0, "BackUpConfig.linear_accel", "finite and > 0",
          linear_accel);
  require(std::isfinite(tolerance) && tolerance > 0.0, "BackUpConfig.tolerance", "finite and > 0", tolerance);
  require(timeout_s > 0.0, "BackUpConfig.timeout_s", "> 0", timeout_s);
  require(std::isfinite(scan_margin) && scan_margin >= 0.0, "BackUpConfig.scan_margin", "finite and >= 0",
          scan_margin);
  collision.validate();
}

BackUp::BackUp(const BackUpConfig& config) : config_((config.validate(), config)), checker_(config.collision) {}

void BackUp::reset() { started_ = false; }

RecoveryOutput BackUp::update(const ControlInput& in) {
  if (!started_) {
    started_ = true;
    start_time_ = in.time;
    start_position_ = in.pose.position();
  }
  RecoveryOutput out;
  const double remaining = config_.distance - (in.pose.position() - start_position_).norm();
  if (const auto end = end_status(remaining, config_.tolerance, in.time - start_time_, config_.timeout_s)) {
    out.status = *end;
    return out;
  }
  const Twist reverse{-config_.speed, 0.0};
  const bool costmap_blocked =
      in.costmap != nullptr &&
      checker_.trajectory_collides(*in.costmap, in.pose, reverse, remaining / config_.speed + 1.0, remaining);
  const bool scan_blocked =
      in.scan != nullptr &&
      scan_blocks_motion(*in.scan, -1.0, config_.collision.robot_radius, remaining + config_.scan_margin);
  if (costmap_blocked || scan_blocked) {
    out.status = RecoveryOutput::Status::Failed;
    return out;
  }
  const double dv = config_.linear_accel * std::max(in.dt, 0.0);
  out.command.v = std::clamp(reverse.v, in.velocity.v - dv, in.velocity.v + dv);
  return out;
}

void WaitConfig::validate() const {
  require(std::isfinite(duration_s) && duration_s >= 0.0, "WaitConfig.duration_s", "finite and >= 0", duration_s);
}

Wait::Wait(const WaitConfig& config) : config_(config) { config_.validate(); }

RecoveryOutput Wait::update(const ControlInput& in) {
  if (!started_) {
    started_ = true;
    start_time_ = in.time;
  }
  RecoveryOutput out;
  if (in.time - start_time_ >= config_.duration_s) out.status = RecoveryOutput::Status::Done;
  return out;
}

RecoverySequence::RecoverySequence(std::vector<std::unique_ptr<RecoveryBehavior>> behaviours)
    : behaviours_(std::move(behaviours)) {
  for (const auto& b : behaviours_)
    if (!b) throw ParameterError("RecoverySequence.behaviours", "must not hold a null behaviour");
}

void RecoverySequence::reset() {
  for (auto& b : behaviours_) b->reset();
  outcomes_.clear();
  current_ = 0;
}

RecoveryOutput RecoverySequence::update(const ControlInput& in) {
  while (current_ < behaviours_.size()) {
    const RecoveryOutput out = behaviours_[current_]->update(in);
    if (out.status == RecoveryOutput::Status::Running) return out;
    outcomes_.push_back(out.status);
    ++current_;
    // The next behaviour starts in this same step, so no control period is wasted on a zero command.
    if (current_ < behaviours_.size()) behaviours_[current_]->reset();
  }
  RecoveryOutput done;
  done.status = RecoveryOutput::Status::Done;
  return done;
}

std::string RecoverySequence::current_name() const {
  return current_ < behaviours_.size() ? behaviours_[current_]->name() : std::string();
}

RecoverySequence make_default_recovery(const WaitConfig& wait, const BackUpConfig& back_up, const SpinConfig& spin) {
  std::vector<std::unique_ptr<RecoveryBehavior>> behaviours;
  behaviours.push_back(std::make_unique<Wait>(wait));
  behaviours.push_back(std::make_unique<BackUp>(back_up));
  behaviours.push_back(std::make_unique<Spin>(spin));
  return RecoverySequence(std::move(behaviours));
}

}  // namespace fhdrl
