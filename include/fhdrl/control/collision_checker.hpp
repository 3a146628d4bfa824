#pragma once
/// Footprint collision checks for a disc-shaped robot on a costmap, and a lidar stop check.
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

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// A pose collides when the centre's cell is inscribed or lethal (or unknown, if so configured)
/// or when the footprint disc overlaps a lethal cell.
class CollisionChecker {
 public:
  /// Throws ParameterError if the config is invalid.
  explicit CollisionChecker(const CollisionCheckConfig& config = {});

  /// Whether the robot centred at p (map frame, metres) collides.
  bool in_collision(const Costmap& costmap, const Vec2& p) const;
  /// Distance from p (map frame, metres) to the nearest lethal cell's square, capped at robot_radius.
  double clearance(const Costmap& costmap, const Vec2& p) const;
  /// Whether driving `command` (robot frame, m/s, rad/s) from `start` for `duration_s` seconds, but at most
  /// `max_distance_m` of travel, reaches a colliding pose. A start that already collides may move only in
  /// ways that never reduce its clearance, so the robot can always back away from an obstacle.
  bool trajectory_collides(const Costmap& costmap, const Pose2& start, const Twist& command, double duration_s,
                           double max_distance_m) const;

  /// The validated configuration.
  const CollisionCheckConfig& config() const { return config_; }

 private:
  CollisionCheckConfig config_;
};

/// Whether a lidar return lies in the corridor swept by the footprint disc when moving straight
/// forward (direction > 0) or backward (direction < 0) for `distance_m` beyond the disc's edge.
/// The lidar is assumed at the robot centre; returns below range_min or non-finite are ignored.
bool scan_blocks_motion(const LaserScan& scan, double direction, double robot_radius, double distance_m);

}  // namespace fhdrl
