#pragma once
/// A deterministic 2D world on a fixed time step: Box2D static boxes from a ground-truth map, a
/// differential-drive Turtlebot3, a raycast lidar and kinematic dynamic obstacles. Nothing here
/// depends on wall time; the same map, config, start and seed give bit-identical runs.
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/types.hpp>
#include <fhdrl/sim/sim_config.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace fhdrl {

class Simulation {
 public:
  /// Builds the world; start is a map-frame pose. Throws ParameterError for a bad config or a start
  /// pose whose footprint disc touches a solid cell, and Error when obstacles cannot be placed.
  Simulation(const OccupancyGrid& ground_truth, const SimConfig& config, const Pose2& start, std::uint64_t seed);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// Advances one physics step (1/physics_hz s) under the command, robot frame (m/s, rad/s);
  /// the command is clamped to the speed and acceleration limits first.
  void step(const Twist& command);
  /// True when a new scan was produced by the last step (every 1/rate_hz s of sim time, the first
  /// at t = 0, ready right after construction).
  bool scan_ready() const;
  /// The latest periodic scan (ranges in metres, angles in the robot frame).
  const LaserScan& last_scan() const;
  /// Casts a scan now from the current pose (for tests and benchmarks; reuses buffers; draws
  /// noise from the same seeded stream as periodic scans).
  const LaserScan& cast_scan();

  /// Simulated time, seconds.
  double time() const;
  /// Ground-truth robot pose, map frame.
  Pose2 pose() const;
  /// Ground-truth lidar pose, map frame (the robot pose moved mount_x ahead).
  Pose2 sensor_pose() const;
  /// Odometry pose, odom frame (coincides with the map frame at the start; drifts when enabled).
  Pose2 odometry() const;
  /// The pose the robot believes, map frame: with config().localization on, the ground truth plus
  /// a bounded, slowly drifting error (LocalizationErrorConfig); otherwise the odometry (which is
  /// the ground truth unless odometry noise is on). The mapper and the controller use this one.
  Pose2 estimated_pose() const;
  /// The estimated lidar pose, map frame (the estimated pose moved mount_x ahead).
  Pose2 estimated_sensor_pose() const;
  /// Velocity achieved over the last step, robot frame (m/s, rad/s).
  Twist velocity() const;
  /// Command after the limits, robot frame (m/s, rad/s), as applied in the last step.
  Twist limited_command() const;
  /// Ground-truth path length, metres.
  double distance_travelled() const;
  /// Contact episodes (a begin while no contact of that kind was touching), robot vs anything.
  int collisions() const;
  /// Contact episodes with the static world.
  int static_collisions() const;
  /// Contact episodes with dynamic obstacles.
  int dynamic_collisions() const;
  /// Whether the robot touches anything now.
  bool in_contact() const;

  /// Box2D box fixtures making up the static world (merged rectangles plus the boundary).
  std::size_t static_fixture_count() const;
  /// Solid cells of the ground truth, cells.
  std::size_t occupied_cell_count() const;
  /// Obstacle poses, map frame.
  std::vector<Pose2> dynamic_obstacle_poses() const;
  /// The validated configuration the world was built with.
  const SimConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fhdrl
