#pragma once
/// Footprint collision checks on a costmap (the circumscribed disc, and the rectangular footprint with
/// the simulator's contact margin), and a lidar stop check.
#include <fhdrl/core/costmap.hpp>
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/types.hpp>

namespace fhdrl {

struct CollisionCheckConfig {
  /// Circumscribed radius of the footprint, metres (waffle_pi 281 x 306 mm -> about 0.21).
  double robot_radius = 0.21;
  /// Whether unknown (255) or off-grid cells under the robot centre count as collisions. Off by
  /// default: an exploring robot drives to the edge of the known map, and the lidar check covers it.
  bool unknown_is_obstacle = false;
  /// The rectangular footprint (waffle_pi), metres along the robot's x and y axes, centred on the
  /// rotation centre. 0 for either turns the rectangle check off (disc only).
  double footprint_length = 0.281;
  double footprint_width = 0.306;
  /// Distance the rectangle must keep from every lethal cell's square, metres. The simulator counts a
  /// contact once two Box2D polygons' cores come within their two skins (b2_polygonRadius = 1 cm
  /// each): the box's corners reach 0.208 + 0.02 m from the centre, beyond the 0.21 m disc.
  double contact_margin = 0.02;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// A position collides when the centre's cell is inscribed or lethal (or unknown, if so configured)
/// or when the footprint disc overlaps a lethal cell; a pose also when the rectangular footprint
/// comes within contact_margin of a lethal cell.
class CollisionChecker {
 public:
  /// Throws ParameterError if the config is invalid.
  explicit CollisionChecker(const CollisionCheckConfig& config = {});

  /// Whether the robot centred at p (map frame, metres) collides.
  bool in_collision(const Costmap& costmap, const Vec2& p) const;
  /// Distance from p (map frame, metres) to the nearest lethal cell's square, capped at robot_radius.
  double clearance(const Costmap& costmap, const Vec2& p) const;
  /// Whether the pose collides: the position's disc check, or the rectangle within contact_margin.
  bool in_collision(const Costmap& costmap, const Pose2& pose) const;
  /// Separation of the rectangular footprint at `pose` from the nearest lethal cell's square, as
  /// Box2D measures it (the largest gap along the face normals of either box; at most the Euclidean
  /// gap, less where corners meet at an angle), capped at contact_margin (0 where they overlap);
  /// contact_margin when the rectangle check is off.
  double footprint_clearance(const Costmap& costmap, const Pose2& pose) const;
  /// Whether turning in place from `start` by `angle` radians (signed) brings the rectangle within
  /// contact_margin of a lethal cell (the disc sweeps nothing). A start already that close may turn
  /// only in ways that never reduce its footprint clearance.
  bool rotation_collides(const Costmap& costmap, const Pose2& start, double angle) const;
  /// Whether driving `command` (robot frame, m/s, rad/s) from `start` for `duration_s` seconds, but at most
  /// `max_distance_m` of travel, reaches a colliding pose. A start that already collides may move only in
  /// ways that never reduce its clearance, so the robot can always back away from an obstacle. The
  /// rectangle is checked at every step too (same rule for a start already within the margin); a
  /// command with v = 0 is checked as rotation_collides over omega * duration_s.
  bool trajectory_collides(const Costmap& costmap, const Pose2& start, const Twist& command, double duration_s,
                           double max_distance_m) const;

  /// Whether the robot, moving at `velocity` now (robot frame, m/s and rad/s), comes within
  /// contact_margin of a lethal cell with its rectangle while it follows `command` for `period_s`
  /// seconds and then brakes to a standstill. Both phases ramp v and omega as the simulator does,
  /// each physics step of `step_s` seconds by at most accel_v (accel_omega) times step_s, so the
  /// check covers the metres and radians the robot coasts after any later stop. No pose at the end
  /// of a physics step is skipped: a pose is tested whenever the motion since the last test may have
  /// used up the clearance beyond the margin found there (conservative advancement). A start already
  /// that close fails only where the rectangle's clearance falls below its start value, so the
  /// robot may still back away from a contact.
  bool stopping_collides(const Costmap& costmap, const Pose2& start, const Twist& velocity, const Twist& command,
                         double period_s, double step_s, double accel_v, double accel_omega) const;

  /// The validated configuration.
  const CollisionCheckConfig& config() const { return config_; }

 private:
  CollisionCheckConfig config_;

  /// The separation footprint_clearance measures, capped at `cap` instead of contact_margin.
  double footprint_separation(const Costmap& costmap, const Pose2& pose, double cap) const;
  /// The least footprint clearance a motion from a start of clearance `start` may come down to:
  /// contact_margin, or for a start already within it, its own (it may only move away).
  double clearance_floor(double start) const {
    return start < config_.contact_margin ? start - 1e-9 : config_.contact_margin;
  }
};

/// Whether a lidar return lies in the corridor swept by the footprint disc when moving straight
/// forward (direction > 0) or backward (direction < 0) for `distance_m` beyond the disc's edge.
/// The lidar is assumed at the robot centre; returns below range_min or non-finite are ignored.
bool scan_blocks_motion(const LaserScan& scan, double direction, double robot_radius, double distance_m);

}  // namespace fhdrl
