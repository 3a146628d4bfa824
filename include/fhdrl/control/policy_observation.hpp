#pragma once
/// The TD3 policy's observation and action encoding, shared by training (learning/nav_env) and
/// inference (control/td3_controller) so the two can never drift apart.
///
/// Observation, obs_dim() = sectors + 4 floats:
///   [0, sectors)   min-pooled lidar: sector k holds the beams whose robot-frame angle lies within
///                  half a sector width of k * 2pi / sectors (sector 0 straight ahead, CCW), value
///                  min(range, range_max) / range_max; no return (+inf) or an empty sector -> 1
///   sectors        goal distance min(d, goal_distance_max) / goal_distance_max, in [0, 1]
///   sectors + 1    goal angle atan2 in the robot frame (REP-103, left positive) / pi, in (-1, 1]
///   sectors + 2    previous linear command v / max_v, in [-max_reverse_v / max_v, 1]
///   sectors + 3    previous angular command omega / max_omega, in [-1, 1]
///   [sectors + 4, 2 sectors + 4)   only with closing_rate: per sector, how much nearer the pooled
///                  range came since the previous build, (r_prev - r) / closing_scale metres,
///                  clipped to [-1, 1] (0 on the first build after reset_history()), where r_prev
///                  pools the previous scan over the same map-frame directions (SectorClosing:
///                  the robot's turn is taken out, its own travel is not). A single scan cannot
///                  tell a moving obstacle from a wall; this is the velocity cue.
/// Action: two tanh outputs a in [-1, 1]^2, omega = a1 * max_omega and
///   v = (a0 + 1) / 2 * max_v                          forward only (max_reverse_v = 0, the paper's), or
///   v = a0 * max_v for a0 >= 0, a0 * max_reverse_v below   with reverse.
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/types.hpp>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace fhdrl {

struct PolicyObservationConfig {
  int sectors = 24;                ///< min-pooled lidar sectors over the full turn
  double range_max = 3.5;          ///< metres; ranges are scaled by this (LDS-01 maximum)
  double goal_distance_max = 5.0;  ///< metres; goal distances beyond it read 1
  double max_v = 0.26;             ///< m/s at a0 = +1 (waffle_pi limit)
  double max_omega = 1.82;         ///< rad/s at |a1| = 1 (waffle_pi limit)
  double max_reverse_v = 0.0;      ///< m/s backwards at a0 = -1; 0: the policy never reverses
  /// Append the per-sector closing rate (needs one build per action period, as in training).
  bool closing_rate = false;
  double closing_scale = 0.1;      ///< metres of approach per build that read 1 (0.5 m/s at 5 Hz)

  /// Observation length, floats.
  int obs_dim() const { return sectors + 4 + (closing_rate ? sectors : 0); }
  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// Metadata keys written into the actor's safetensors `__metadata__`.
inline constexpr const char* kObsVersionKey = "fhdrl.obs.version";
inline constexpr const char* kObsLayoutKey = "fhdrl.obs.layout";
inline constexpr const char* kObsSectorsKey = "fhdrl.obs.sectors";
inline constexpr const char* kObsBeamsKey = "fhdrl.obs.beams";
inline constexpr const char* kObsRangeMaxKey = "fhdrl.obs.range_max";
inline constexpr const char* kObsRangeScalingKey = "fhdrl.obs.range_scaling";
inline constexpr const char* kObsGoalDistanceMaxKey = "fhdrl.obs.goal_distance_max";
inline constexpr const char* kObsGoalEncodingKey = "fhdrl.obs.goal_encoding";
inline constexpr const char* kActionMaxVKey = "fhdrl.action.max_v";
inline constexpr const char* kActionMaxOmegaKey = "fhdrl.action.max_omega";
inline constexpr const char* kActionScalingKey = "fhdrl.action.scaling";
inline constexpr const char* kActionMaxReverseVKey = "fhdrl.action.max_reverse_v";  ///< absent: 0
inline constexpr const char* kObsClosingRateKey = "fhdrl.obs.closing_rate";    ///< "0" or "1"; absent: "0"
inline constexpr const char* kObsClosingScaleKey = "fhdrl.obs.closing_scale";  ///< metres, with closing_rate

/// The encoding an actor was trained with, read from its metadata (sectors, ranges, action limits,
/// closing rate), so a controller or an evaluation adapts to the file instead of a config. Throws
/// FormatError(path, ...) naming a missing or unparsable key.
PolicyObservationConfig observation_config_from_metadata(const std::map<std::string, std::string>& metadata,
                                                         const std::string& path);

/// How much nearer each min-pooled lidar sector came since the previous scan, metres. The previous
/// scan is re-pooled over the directions of the current sectors in the map frame (its beams shifted
/// by the yaw change), so turning on the spot reads 0 and only approach (the robot's travel, or an
/// obstacle's) counts: without this, a 0.36 rad turn per action moves every wall by more than a
/// 15 deg sector and drowns the cue. Allocates only when the beam count grows.
class SectorClosing {
 public:
  /// sectors as PolicyObservationConfig::sectors; ranges are capped at range_max metres.
  SectorClosing(int sectors, double range_max);
  /// Forget the previous scan: the next update() reads 0 everywhere.
  void reset() { has_previous_ = false; }
  /// Writes `sectors` values, previous minus current pooled range in metres (positive: nearer),
  /// and keeps this scan. yaw: robot heading in the map frame, radians.
  void update(const LaserScan& scan, double yaw, float* out);

 private:
  int sectors_;
  double range_max_;
  std::vector<float> previous_ranges_;
  double previous_angle_min_ = 0.0;
  double previous_increment_ = 0.0;
  double previous_yaw_ = 0.0;
  bool has_previous_ = false;
  std::vector<float> now_, before_;
};

/// Builds observations; keeps the beam -> sector table of the last scan layout, so repeated
/// calls with the same scan geometry do not allocate.
class PolicyObservation {
 public:
  /// Throws ParameterError for an invalid config.
  explicit PolicyObservation(const PolicyObservationConfig& config = {});

  const PolicyObservationConfig& config() const { return config_; }
  int obs_dim() const { return config_.obs_dim(); }

  /// Writes obs_dim() floats to out. scan: robot-frame beams (lidar at the robot centre); robot and
  /// goal: map frame (metres, radians); previous_command: the last command sent, robot frame (m/s, rad/s).
  /// With closing_rate the builder remembers this scan's sectors for the next call.
  void build(const LaserScan& scan, const Pose2& robot, const Vec2& goal, const Twist& previous_command, float* out);

  /// Writes the `sectors` pooled lidar values of scan (unitless, [0, 1]) to out.
  void pool_scan(const LaserScan& scan, float* out);

  /// Forget the previous scan (a new episode, or the robot was teleported): the next build reads
  /// a closing rate of 0.
  void reset_history() { closing_.reset(); }

  /// Policy action (two values in [-1, 1], clipped) -> robot-frame command, m/s and rad/s.
  Twist action_to_command(const float* action) const;
  /// The inverse: the action (2 values in [-1, 1]) that gives `command`, clamped to the limits.
  void command_to_action(const Twist& command, float* action) const;

  /// Smallest finite range of the scan, metres (+inf when no beam hit).
  static double min_range(const LaserScan& scan);

  /// Metadata describing this encoding, to store beside the actor's weights. `beams` is the lidar
  /// beam count it was trained with (informational: pooling works on any beam count).
  std::map<std::string, std::string> metadata(int beams = 360) const;

  /// Throws FormatError(path, ...) naming the key when `metadata` (read from the weights file at
  /// `path`) lacks a key of this encoding or records a different value for it.
  void check_metadata(const std::map<std::string, std::string>& metadata, const std::string& path) const;

 private:
  void update_sector_table(const LaserScan& scan);

  PolicyObservationConfig config_;
  std::vector<int> beam_sector_;  // sector of each beam of the cached scan layout
  SectorClosing closing_;
  double cached_angle_min_ = 0.0;
  double cached_increment_ = 0.0;
};

}  // namespace fhdrl
