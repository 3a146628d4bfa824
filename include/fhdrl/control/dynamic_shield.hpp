#pragma once
/// A safety shield against moving obstacles for a learned local controller. Each action period it
/// predicts, for the policy's command held over a short horizon, whether a moving obstacle the
/// lidar tracker follows (constant velocity) comes within reach of the robot's disc. If one does,
/// it sends instead the command of a small (v, omega) grid whose first predicted contact, with the
/// moving obstacles or with any other lidar return, comes latest (ties: the command nearest the
/// policy's). Without a predicted contact with a moving obstacle it never changes the command,
/// so static obstacles stay the policy's (and the costmap safety filter's) business.
#include <fhdrl/control/moving_obstacle_tracker.hpp>
#include <fhdrl/control/policy_observation.hpp>
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/types.hpp>

#include <vector>

namespace fhdrl {

struct DynamicShieldConfig {
  bool enabled = true;
  double horizon_s = 2.0;       ///< seconds a command is held in the prediction
  double time_step = 0.1;       ///< seconds between predicted poses
  double robot_radius = 0.21;   ///< metres, the footprint's circumscribed disc
  double margin = 0.05;         ///< metres added to robot + obstacle radius for a moving obstacle
  double static_margin = 0.01;  ///< metres added to the robot radius for any other lidar return
  double static_range = 1.5;    ///< metres: other returns farther than this are ignored
  int speed_steps = 4;          ///< forward speeds 0, max_v / speed_steps, ..., max_v
  int reverse_steps = 0;        ///< reverse speeds down to -max_reverse_v (0: never reverse)
  /// m/s: a backing speed the shield may use beyond its command limits' own max_reverse_v (the
  /// larger of the two counts), so that a policy that never reverses can still be backed out of an
  /// obstacle's way. 0 adds nothing.
  double max_reverse_v = 0.0;
  int omega_steps = 4;          ///< turn rates -max_omega .. max_omega in 2 * omega_steps + 1 values
  MovingObstacleTrackerConfig tracker;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// The command limits the shield chooses within (the policy's action range).
struct CommandLimits {
  double max_v = 0.26;          ///< m/s
  double max_reverse_v = 0.0;   ///< m/s backwards
  double max_omega = 1.82;      ///< rad/s
};

/// The range of a policy's commands (PolicyObservation::action_to_command) as shield limits.
CommandLimits command_limits(const PolicyObservationConfig& observation);

/// Making room: the straight commands (speed `speed`, omega 0, robot frame) that take a robot at
/// `pose` (map frame) away from the nearest track seen in the last scan whose blob lies within
/// `gap` metres of the robot's disc (`robot_radius`), best first: away from it (backwards when it
/// lies ahead), and, when it lies beside the robot (within 5 cm of the line across the robot's
/// centre), the other way too. Empty when no track is that close. Any track counts, moving or not:
/// an obstacle that bounces between the robot and a wall is on average where it was, so no
/// prediction of its motion shows a threat, and it touches the robot every half second until the
/// robot moves.
std::vector<Twist> room_making_commands(const Pose2& pose, const std::vector<TrackedObstacle>& tracks,
                                        double robot_radius, double gap, double speed);

class DynamicShield {
 public:
  /// Throws ParameterError for an invalid config.
  DynamicShield(const DynamicShieldConfig& config, const CommandLimits& limits);

  /// Feeds one scan (robot frame beams, lidar at `sensor_pose`, map frame) to the tracker (not
  /// when disabled).
  void observe(const LaserScan& scan, const Pose2& sensor_pose, double time);
  /// The command to send instead of `policy` (robot frame) from `pose` (map frame), given the
  /// scan last observed. Returns `policy` unchanged when the shield is disabled or sees no threat.
  Twist filter(const Twist& policy, const Pose2& pose);
  /// Forgets the tracks (a new episode or trial).
  void reset();

  /// Seconds until the first predicted contact of `command` held from `pose`: with the moving
  /// tracks only, or (with_static) also with the other returns of the last scan; +inf when none
  /// within the horizon.
  double time_to_contact(const Twist& command, const Pose2& pose, bool with_static) const;
  /// Whether the last filter() call replaced the policy's command.
  bool intervened() const { return intervened_; }
  const MovingObstacleTracker& tracker() const { return tracker_; }
  const DynamicShieldConfig& config() const { return config_; }

 private:
  DynamicShieldConfig config_;
  CommandLimits limits_;
  MovingObstacleTracker tracker_;
  std::vector<TrackedObstacle> moving_;
  std::vector<Vec2> static_points_;
  bool intervened_ = false;
};

}  // namespace fhdrl
