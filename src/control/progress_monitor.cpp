#include <fhdrl/control/progress_monitor.hpp>
#include <fhdrl/core/error.hpp>

#include <cmath>

namespace fhdrl {

void ProgressMonitorConfig::validate() const {
  require(std::isfinite(min_distance) && min_distance > 0.0, "ProgressMonitorConfig.min_distance", "finite and > 0",
          min_distance);
  require(min_rotation > 0.0, "ProgressMonitorConfig.min_rotation", "> 0 (infinity ignores rotation)", min_rotation);
  require(std::isfinite(window_s) && window_s > 0.0, "ProgressMonitorConfig.window_s", "finite and > 0", window_s);
}

ProgressMonitor::ProgressMonitor(const ProgressMonitorConfig& config) : config_(config) { config_.validate(); }

void ProgressMonitor::reset(double time_s, const Pose2& pose) {
  started_ = true;
  start_time_ = time_s;
  last_progress_time_ = time_s;
  now_ = time_s;
  reference_ = pose;
}

void ProgressMonitor::update(double time_s, const Pose2& pose) {
  if (!started_) {
    reset(time_s, pose);
    return;
  }
  now_ = time_s;
  const bool moved = (pose.position() - reference_.position()).norm() > config_.min_distance;
  const bool turned = std::abs(wrap_angle(pose.yaw - reference_.yaw)) > config_.min_rotation;
  if (moved || turned) {
    reference_ = pose;
    last_progress_time_ = time_s;
  }
}

}  // namespace fhdrl
