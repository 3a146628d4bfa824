#pragma once
/// Configuration of the simulated world: robot, lidar, dynamic obstacles, odometry noise,
/// localization error.
/// Defaults are the Turtlebot3 waffle_pi with its LDS-01 lidar (docs/design/references.md).
#include <fhdrl/core/robot_description.hpp>

#include <string>

namespace fhdrl {

/// LDS-01 style 2D lidar, mounted at the robot centre unless mount_x says otherwise.
struct LidarConfig {
  int beams = 360;                ///< beams over a full turn, beam 0 along the robot x axis
  double range_min = 0.12;        ///< metres; closer returns read +inf
  double range_max = 3.5;         ///< metres; no return within it reads +inf
  double rate_hz = 5.0;           ///< scans per simulated second
  double noise_stddev = 0.0;      ///< metres, Gaussian added to every hit
  double dropout = 0.0;           ///< probability that a beam gives no reading (NaN, REP-117)
  double mount_x = 0.0;           ///< metres ahead of the robot centre, robot frame
  /// Cast beams through Box2D's broadphase (b2World::RayCast) instead of the exact grid walk over
  /// the static cells plus a direct test against each obstacle. Both give the same ranges; the
  /// grid walk is faster on large maps (see BM_Scan360).
  bool use_broadphase = false;

  /// Throws ParameterError naming the field and value.
  void validate() const;
};

/// Kinematic obstacles that move by a seeded rule, seen by the lidar and colliding with the robot.
struct DynamicObstaclesConfig {
  enum class Shape { Box, Cylinder };
  /// Patrol: back and forth between the start and a random free waypoint in line of sight.
  /// Bounce: constant speed in a random direction, reflected when the next step would hit a wall
  /// or another obstacle, and away from the robot on contact with it.
  enum class Motion { Patrol, Bounce };

  int count = 0;
  Shape shape = Shape::Cylinder;
  double size = 0.3;                ///< metres: box side or cylinder diameter
  double speed = 0.2;               ///< m/s
  Motion motion = Motion::Bounce;
  double min_start_distance = 1.0;  ///< metres between the robot start and any obstacle centre

  /// Throws ParameterError naming the field and value.
  void validate() const;
};

/// "box" or "cylinder" / "patrol" or "bounce": the names the config files use.
const char* to_string(DynamicObstaclesConfig::Shape shape);
const char* to_string(DynamicObstaclesConfig::Motion motion);
/// The shape or motion of that name; ParameterError naming `field` and the valid names otherwise.
DynamicObstaclesConfig::Shape parse_obstacle_shape(const std::string& name, const std::string& field);
DynamicObstaclesConfig::Motion parse_obstacle_motion(const std::string& name, const std::string& field);

/// Odometry drift, a random walk: each step's travelled distance ds and turned angle dθ get
/// Gaussian errors with variance translation_stddev²·|ds| and rotation_stddev²·|dθ|, so after 1 m
/// (1 rad) the error stddev is translation_stddev m (rotation_stddev rad) whatever the step rate.
struct OdometryNoiseConfig {
  bool enabled = false;
  double translation_stddev = 0.02;  ///< metres per sqrt(metre travelled)
  double rotation_stddev = 0.02;     ///< radians per sqrt(radian turned)

  /// Throws ParameterError naming the field and value.
  void validate() const;
};

/// What a localizer (AMCL, a SLAM front end) leaves: the estimated pose is the ground truth plus an
/// error in the map frame that drifts slowly and stays bounded. Each of x, y and yaw follows its own
/// Ornstein-Uhlenbeck process with stationary stddev half its bound and correlation time
/// correlation_time_s, started from a stationary draw; the position error's norm is clamped to
/// error_xy_m and the yaw error to error_yaw_rad. Off while both bounds are 0 (the default). The
/// draws come from their own seeded stream, so turning it on shifts no other random draw.
struct LocalizationErrorConfig {
  double error_xy_m = 0.0;           ///< metres, bound on the position error's norm (0: none)
  double error_yaw_rad = 0.0;        ///< radians, bound on the yaw error (0: none)
  double correlation_time_s = 20.0;  ///< simulated seconds over which the error decorrelates

  bool enabled() const { return error_xy_m > 0.0 || error_yaw_rad > 0.0; }
  /// Throws ParameterError naming the field and value.
  void validate() const;
};

struct SimConfig {
  double physics_hz = 100.0;         ///< fixed physics steps per simulated second
  int velocity_iterations = 4;       ///< Box2D solver iterations (few bodies, few are enough)
  int position_iterations = 2;
  /// Unknown cells and everything outside the image block the robot and the lidar; SLAM maps
  /// are closed only this way.
  bool treat_unknown_as_solid = true;
  RobotDescription robot;
  LidarConfig lidar;
  DynamicObstaclesConfig obstacles;
  OdometryNoiseConfig odometry;
  LocalizationErrorConfig localization;

  /// Validates every member; throws ParameterError naming the field and value.
  void validate() const;
};

}  // namespace fhdrl
