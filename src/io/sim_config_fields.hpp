#pragma once
// Library-private (not installed), for the config loaders only (exploration and learning, which
// link io and sim): the YAML keys of the simulator's config, one list for both files, so a sim,
// robot, lidar, obstacle or odometry key reads the same in a trial config and a training config.
#include <fhdrl/sim/sim_config.hpp>

#include "io/yaml_sections.hpp"

namespace fhdrl::yaml_sections {

/// Sections sim, robot and lidar.
inline void add_sim_fields(FieldTable& t, SimConfig& sim) {
  t.add("sim", "physics_hz", sim.physics_hz);
  t.add("sim", "velocity_iterations", sim.velocity_iterations);
  t.add("sim", "position_iterations", sim.position_iterations);
  t.add("sim", "treat_unknown_as_solid", sim.treat_unknown_as_solid);
  RobotDescription& r = sim.robot;
  t.add("robot", "length", r.length);
  t.add("robot", "width", r.width);
  t.add("robot", "disc_footprint", r.disc_footprint);
  t.add("robot", "mass", r.mass);
  t.add("robot", "footprint_radius", r.footprint_radius);
  t.add("robot", "max_v", r.max_v);
  t.add("robot", "max_omega", r.max_omega);
  t.add("robot", "max_accel_v", r.max_accel_v);
  t.add("robot", "max_accel_omega", r.max_accel_omega);
  LidarConfig& l = sim.lidar;
  t.add("lidar", "beams", l.beams);
  t.add("lidar", "range_min", l.range_min);
  t.add("lidar", "range_max", l.range_max);
  t.add("lidar", "rate_hz", l.rate_hz);
  t.add("lidar", "noise_stddev", l.noise_stddev);
  t.add("lidar", "dropout", l.dropout);
  t.add("lidar", "mount_x", l.mount_x);
  t.add("lidar", "use_broadphase", l.use_broadphase);
}

/// Section odometry.
inline void add_odometry_fields(FieldTable& t, OdometryNoiseConfig& o) {
  t.add("odometry", "enabled", o.enabled);
  t.add("odometry", "translation_stddev", o.translation_stddev);
  t.add("odometry", "rotation_stddev", o.rotation_stddev);
}

/// Section localization.
inline void add_localization_fields(FieldTable& t, LocalizationErrorConfig& l) {
  t.add("localization", "error_xy_m", l.error_xy_m);
  t.add("localization", "error_yaw_rad", l.error_yaw_rad);
  t.add("localization", "correlation_time_s", l.correlation_time_s);
}

/// Section obstacles.
inline void add_obstacle_fields(FieldTable& t, DynamicObstaclesConfig& o) {
  using Shape = DynamicObstaclesConfig::Shape;
  using Motion = DynamicObstaclesConfig::Motion;
  t.add("obstacles", "count", o.count);
  t.add_enum(
      "obstacles", "shape", o.shape, [](const std::string& v) { return parse_obstacle_shape(v, "obstacles.shape"); },
      [](Shape v) { return to_string(v); });
  t.add("obstacles", "size", o.size);
  t.add("obstacles", "speed", o.speed);
  t.add_enum(
      "obstacles", "motion", o.motion,
      [](const std::string& v) { return parse_obstacle_motion(v, "obstacles.motion"); },
      [](Motion v) { return to_string(v); });
  t.add("obstacles", "min_start_distance", o.min_start_distance);
}

}  // namespace fhdrl::yaml_sections
