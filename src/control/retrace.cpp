// Retrace (back along the track the robot came by) and Fallback (the first of several behaviours
// that works), the last resorts after the escape.
#include <fhdrl/control/recovery.hpp>
#include <fhdrl/core/error.hpp>

#include <algorithm>
#include <cmath>

namespace fhdrl {

void RetraceConfig::validate() const {
  require(std::isfinite(distance) && distance > 0.0, "RetraceConfig.distance", "finite and > 0", distance);
  require(std::isfinite(speed) && speed > 0.0, "RetraceConfig.speed", "finite and > 0", speed);
  require(std::isfinite(lookahead) && lookahead > 0.0, "RetraceConfig.lookahead", "finite and > 0", lookahead);
  require(std::isfinite(heading_gain) && heading_gain > 0.0, "RetraceConfig.heading_gain", "finite and > 0",
          heading_gain);
  require(std::isfinite(max_angular_vel) && max_angular_vel > 0.0, "RetraceConfig.max_angular_vel",
          "finite and > 0", max_angular_vel);
  require(std::isfinite(max_heading_error) && max_heading_error > 0.0 && max_heading_error < M_PI,
          "RetraceConfig.max_heading_error", "in (0, pi)", max_heading_error);
  require(std::isfinite(tolerance) && tolerance > 0.0, "RetraceConfig.tolerance", "finite and > 0", tolerance);
  require(std::isfinite(linear_accel) && linear_accel > 0.0, "RetraceConfig.linear_accel", "finite and > 0",
          linear_accel);
  require(std::isfinite(angular_accel) && angular_accel > 0.0, "RetraceConfig.angular_accel", "finite and > 0",
          angular_accel);
  require(std::isfinite(timeout_s) && timeout_s > 0.0, "RetraceConfig.timeout_s", "finite and > 0", timeout_s);
  collision.validate();
}

Retrace::Retrace(const RetraceConfig& config) : config_(config), checker_(config.collision) { config_.validate(); }

void Retrace::reset() {
  started_ = false;
  way_back_.clear();
  next_ = 0;
}

RecoveryOutput Retrace::update(const ControlInput& in) {
  RecoveryOutput out;
  out.status = RecoveryOutput::Status::Failed;
  if (!started_) {
    started_ = true;
    start_time_ = in.time;
    // The track's last `distance` metres, from the robot backwards.
    way_back_.assign(1, in.pose.position());
    double length = 0.0;
    for (auto it = track_.rbegin(); it != track_.rend() && length < config_.distance; ++it) {
      const double step = (*it - way_back_.back()).norm();
      if (step < 1e-6) continue;
      length += step;
      way_back_.push_back(*it);
    }
    next_ = 1;
    if (length < 0.1) return out;
  }
  if (in.costmap == nullptr || way_back_.size() < 2 || in.time - start_time_ > config_.timeout_s) return out;
  const Vec2 p = in.pose.position();
  // Points passed: those the robot is nearer to the one after, and the end once within the tolerance.
  while (next_ + 1 < way_back_.size() && (way_back_[next_ + 1] - p).norm() <= (way_back_[next_] - p).norm()) ++next_;
  if (next_ + 1 == way_back_.size() && (way_back_.back() - p).norm() < config_.tolerance) {
    out.status = RecoveryOutput::Status::Done;
    return out;
  }
  // The point `lookahead` metres further along the way back from the next one (or the end).
  std::size_t aim = next_;
  for (double along = (way_back_[next_] - p).norm(); aim + 1 < way_back_.size() && along < config_.lookahead; ++aim)
    along += (way_back_[aim + 1] - way_back_[aim]).norm();
  const Vec2 to = way_back_[aim] - p;
  const double back_yaw = wrap_angle(in.pose.yaw + M_PI);
  const double error = wrap_angle(std::atan2(to.y(), to.x()) - back_yaw);
  if (std::abs(error) > config_.max_heading_error) return out;  // the way back bends more than a box can follow in reverse
  const double dt = std::max(in.dt, 0.0);
  Twist command;
  const double dv = config_.linear_accel * dt, dw = config_.angular_accel * dt;
  command.v = std::clamp(-config_.speed, in.velocity.v - dv, in.velocity.v + dv);
  const double w = std::clamp(config_.heading_gain * error, -config_.max_angular_vel, config_.max_angular_vel);
  command.omega = std::clamp(w, in.velocity.omega - dw, in.velocity.omega + dw);
  constexpr double kHorizonS = 0.5;
  if (checker_.trajectory_collides(*in.costmap, in.pose, command, kHorizonS, config_.speed * kHorizonS)) return out;
  out.status = RecoveryOutput::Status::Running;
  out.command = command;
  return out;
}

Fallback::Fallback(std::vector<std::unique_ptr<RecoveryBehavior>> behaviours) : behaviours_(std::move(behaviours)) {
  if (behaviours_.empty()) throw ParameterError("Fallback.behaviours", "must not be empty");
  for (const auto& b : behaviours_)
    if (!b) throw ParameterError("Fallback.behaviours", "must not hold a null behaviour");
}

std::string Fallback::name() const { return behaviours_[std::min(current_, behaviours_.size() - 1)]->name(); }

void Fallback::reset() {
  for (auto& b : behaviours_) b->reset();
  current_ = 0;
}

void Fallback::reset_from(std::size_t stage) {
  reset();
  current_ = std::min(stage, behaviours_.size() - 1);
}

void Fallback::set_path(const Path& path) {
  for (auto& b : behaviours_) b->set_path(path);
}

void Fallback::set_track(const Path& track) {
  for (auto& b : behaviours_) b->set_track(track);
}

RecoveryOutput Fallback::update(const ControlInput& in) {
  while (current_ < behaviours_.size()) {
    const RecoveryOutput out = behaviours_[current_]->update(in);
    if (out.status != RecoveryOutput::Status::Failed) return out;  // Running or Done
    if (++current_ < behaviours_.size()) behaviours_[current_]->reset();
  }
  RecoveryOutput failed;
  failed.status = RecoveryOutput::Status::Failed;
  return failed;
}

}  // namespace fhdrl
