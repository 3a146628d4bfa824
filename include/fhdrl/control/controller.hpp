#pragma once
/// The local controller interface: turns the robot's state and a global path into a velocity command.
/// Implemented by the classical RegulatedPurePursuit and (later) a TD3 policy controller.
#include <fhdrl/core/costmap.hpp>
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/types.hpp>

#include <string>

namespace fhdrl {

/// What a controller sees at one control step. Pointers may be null when that input is unavailable.
struct ControlInput {
  Pose2 pose;                         ///< map frame, metres / radians
  Twist velocity;                     ///< current measured velocity, robot frame, m/s and rad/s
  const Costmap* costmap = nullptr;   ///< map-frame costmap (Nav2 values), not owned
  const LaserScan* scan = nullptr;    ///< lidar scan, beams in the robot frame (lidar at the robot centre), not owned
  double dt = 0.05;                   ///< control period, seconds (> 0)
  double time = 0.0;                  ///< seconds, monotonic
};

struct ControlOutput {
  enum class Status { Running, GoalReached, Blocked };
  Twist command;                      ///< robot frame, m/s and rad/s
  Status status = Status::Running;
};

class Controller {
 public:
  virtual ~Controller();
  /// A short stable identifier, e.g. "regulated_pure_pursuit".
  virtual std::string name() const = 0;
  /// Replaces the path to follow (map frame, metres); the last point is the goal.
  virtual void set_path(const Path& path) = 0;
  /// One control step; the command is in the robot frame (m/s, rad/s).
  virtual ControlOutput compute(const ControlInput& in) = 0;
  /// Forgets the path and any internal state.
  virtual void reset() = 0;
  /// Whether its commands already pass a shield against moving obstacles (DynamicShield), so a
  /// caller need not filter them again.
  virtual bool shields_itself() const { return false; }
};

}  // namespace fhdrl
