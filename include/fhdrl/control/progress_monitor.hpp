#pragma once
/// Detects a robot that is not getting anywhere (explore_lite's progress timeout, Nav2's progress checker).
#include <fhdrl/core/types.hpp>

namespace fhdrl {

struct ProgressMonitorConfig {
  double min_distance = 0.2;       ///< m the robot must move from the reference pose to count as progress
  double min_rotation = M_PI / 2;  ///< rad of net turn that also counts as progress (spinning to look around)
  double window_s = 10.0;          ///< s without progress before no_progress() holds

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// Fed (time, pose) samples; progress means leaving a min_distance disc around the last reference
/// pose or turning min_rotation from its yaw, which then becomes the new reference.
class ProgressMonitor {
 public:
  /// Throws ParameterError if the config is invalid.
  explicit ProgressMonitor(const ProgressMonitorConfig& config = {});

  /// Starts watching at `time_s` (seconds) from `pose` (map frame).
  void reset(double time_s, const Pose2& pose);
  /// Adds a sample (seconds, map frame); the first one after construction acts as reset().
  void update(double time_s, const Pose2& pose);

  /// Whether window_s has passed since the last progress, as of the latest sample.
  bool no_progress() const { return started_ && now_ - last_progress_time_ >= config_.window_s; }
  /// Seconds since the last progress, as of the latest sample.
  double time_without_progress() const { return started_ ? now_ - last_progress_time_ : 0.0; }
  /// Time (s) of the last progress (or of reset()).
  double last_progress_time() const { return last_progress_time_; }
  /// Time (s) the monitor was last reset (goal start), for "give up after N s" rules.
  double start_time() const { return start_time_; }
  /// Map-frame pose progress is measured from.
  const Pose2& reference_pose() const { return reference_; }
  /// The validated configuration.
  const ProgressMonitorConfig& config() const { return config_; }

 private:
  ProgressMonitorConfig config_;
  bool started_ = false;
  double start_time_ = 0.0;
  double last_progress_time_ = 0.0;
  double now_ = 0.0;
  Pose2 reference_;
};

}  // namespace fhdrl
