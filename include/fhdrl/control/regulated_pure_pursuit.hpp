#pragma once
/// Regulated Pure Pursuit (Nav2 RPP semantics) with Turtlebot3 waffle_pi limits.
#include <fhdrl/control/collision_checker.hpp>
#include <fhdrl/control/controller.hpp>
#include <fhdrl/planning/path_utils.hpp>

#include <cstddef>
#include <vector>

namespace fhdrl {

/// The largest goal tolerance a controller accepts, metres: beyond it "reached" stops meaning it.
inline constexpr double kMaxGoalTolerance = 2.0;
/// rad: a robot whose heading is this close to the carrot's bearing faces it (see compute()).
inline constexpr double kAlignedHeading = 0.05;

struct RppConfig {
  double max_linear_vel = 0.26;        ///< m/s (waffle_pi)
  double max_angular_vel = 1.82;       ///< rad/s (waffle_pi)
  double max_linear_accel = 2.5;       ///< m/s^2, applied to speed-up and slow-down
  double max_angular_accel = 3.2;      ///< rad/s^2

  bool use_velocity_scaled_lookahead = true;
  double lookahead_dist = 0.6;         ///< m, used when the look-ahead is not velocity-scaled
  double lookahead_time = 1.5;         ///< s, look-ahead = |v| * lookahead_time, clamped below
  double min_lookahead_dist = 0.3;     ///< m
  double max_lookahead_dist = 0.9;     ///< m

  bool use_rotate_to_heading = true;
  double rotate_to_heading_min_angle = 0.785;    ///< rad: spin in place when the carrot is further off-heading
  double rotate_to_heading_angular_vel = 1.8;    ///< rad/s

  double regulated_linear_scaling_min_radius = 0.9;  ///< m: slow down on arcs tighter than this
  double regulated_linear_scaling_min_speed = 0.05;  ///< m/s: regulation never goes below this
  bool use_cost_regulated_linear_velocity_scaling = true;
  double inscribed_radius = 0.21;                ///< m, must match the costmap's inflation
  double inflation_cost_scaling_factor = 3.0;    ///< 1/m, must match the costmap's inflation
  double cost_scaling_dist = 0.6;                ///< m: slow down when an obstacle is closer than this
  double cost_scaling_gain = 1.0;

  double approach_velocity_scaling_dist = 0.6;   ///< m of remaining path where the approach slow-down starts
  double min_approach_linear_velocity = 0.05;    ///< m/s
  double goal_tolerance = 0.25;                  ///< m, Euclidean distance to the last path point

  double max_allowed_time_to_collision = 1.0;    ///< s of forward simulation, capped at the carrot distance
  CollisionCheckConfig collision;                ///< footprint disc for the costmap check
  double scan_stop_distance = 0.1;               ///< m beyond the footprint: lidar emergency stop distance

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

class RegulatedPurePursuit final : public Controller {
 public:
  /// Throws ParameterError if the config is invalid.
  explicit RegulatedPurePursuit(const RppConfig& config = {});

  /// "regulated_pure_pursuit".
  std::string name() const override { return "regulated_pure_pursuit"; }
  /// Path in the map frame, metres; the last point is the goal.
  void set_path(const Path& path) override;
  /// One control step (robot-frame command, m/s and rad/s). Throws ParameterError if in.dt <= 0.
  /// GoalReached (zero command) within goal_tolerance of the last point; Blocked (zero command, not
  /// rate-limited: an emergency stop) when there is no path, or when the command's forward simulation on
  /// the costmap collides or the scan shows an obstacle in the corridor ahead while the robot already
  /// faces the carrot (within kAlignedHeading); facing elsewhere, a blocked command becomes a turn in
  /// place toward the carrot (Running). Turning in place is never blocked: the disc footprint sweeps
  /// nothing new. Acceleration limits are taken from in.velocity.
  ControlOutput compute(const ControlInput& in) override;
  /// Forgets the path and the progress along it.
  void reset() override;

  /// The validated configuration.
  const RppConfig& config() const { return config_; }
  /// Map-frame carrot point (metres) of the last compute() call, for visualisation.
  const Vec2& last_carrot() const { return last_carrot_; }
  /// Whether the last compute() rotated in place to face the path.
  bool last_rotated_to_heading() const { return rotating_; }

 private:
  /// Speed limit (m/s) from the cost under the robot: obstacles closer than cost_scaling_dist slow it.
  double cost_regulated_speed(const Costmap& costmap, const Vec2& p, double speed) const;
  /// The in-place turn toward the carrot, rate-limited from `now` over dt seconds, braking to end
  /// `end_error` rad short of facing it (the spin's hand-over angle, or 0 to face it).
  Twist rotate_to_heading(double heading_error, double end_error, const Twist& now, double dt) const;
  /// The path-following speed (m/s) before rate limits: curvature, cost and approach regulated.
  double regulated_speed(double curvature, const PathProjection& proj, const ControlInput& in) const;
  /// Whether `cmd` would hit the costmap's obstacles or the scan's returns (emergency stop).
  bool motion_blocked(const ControlInput& in, const Twist& cmd, double carrot_dist) const;

  RppConfig config_;
  CollisionChecker checker_;
  Path path_;
  std::vector<double> arc_;  ///< cumulative arc length at each path vertex, metres
  std::size_t progress_ = 0; ///< vertex the robot last projected near; the search never goes back
  Vec2 last_carrot_{0.0, 0.0};
  bool rotating_ = false;
};

}  // namespace fhdrl
