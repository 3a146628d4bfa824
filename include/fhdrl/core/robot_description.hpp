#pragma once
/// The one source of the robot's numbers: its body, the disc every planner and controller keeps
/// clear of obstacles, and its drive limits. Defaults are the Turtlebot3 waffle_pi (see
/// docs/design/references.md); configs that need a radius or a limit take it from here.
namespace fhdrl {

struct RobotDescription {
  double length = 0.281;          ///< metres, along the robot x axis
  double width = 0.306;           ///< metres, along the robot y axis
  /// Collide as the circumscribed disc instead of the box: rotation in place can then never
  /// wedge the robot, at the price of a slightly fatter body.
  bool disc_footprint = false;
  double mass = 1.8;              ///< kg (waffle_pi), only matters when pushed by obstacles
  /// The disc the costmap's inscribed cost, the collision checks and the shield keep clear,
  /// metres: the waffle_pi's circumscribed radius (0.208) rounded up to the next centimetre.
  double footprint_radius = 0.21;
  double max_v = 0.26;            ///< m/s (the waffle_pi's Nav2 limit)
  double max_omega = 1.82;        ///< rad/s
  double max_accel_v = 2.5;       ///< m/s^2
  double max_accel_omega = 3.2;   ///< rad/s^2

  /// Radius of the disc that holds the length x width box, metres.
  double circumscribed_radius() const;
  /// Throws ParameterError naming the field and value: every number positive and finite, and
  /// footprint_radius at least the box's circumscribed radius.
  void validate() const;
};

}  // namespace fhdrl
