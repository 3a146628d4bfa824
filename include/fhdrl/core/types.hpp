#pragma once
/// Small value types shared by every module. Frames follow REP-103: x forward, y left, yaw CCW.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace fhdrl {

/// A point or vector in the map frame, metres.
using Vec2 = Eigen::Vector2d;

/// A polyline in the map frame, metres.
using Path = std::vector<Vec2>;

/// A planar pose in the map frame: position in metres, yaw in radians (CCW from +x).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  /// Position in metres.
  Vec2 position() const { return {x, y}; }
};

/// A velocity command in the robot frame: v in m/s (forward), omega in rad/s (CCW).
struct Twist {
  double v = 0.0;
  double omega = 0.0;
};

/// One step of the drive's velocity ramp: v and omega each move towards `goal` by at most
/// max_dv (max_dw), the acceleration limit times the step. The simulator applies it at every
/// physics step, and CollisionChecker::stopping_collides predicts the robot's motion with it.
inline Twist ramp_towards(const Twist& now, const Twist& goal, double max_dv, double max_dw) {
  return {now.v + std::clamp(goal.v - now.v, -max_dv, max_dv),
          now.omega + std::clamp(goal.omega - now.omega, -max_dw, max_dw)};
}

/// Wraps an angle to (-pi, pi], radians.
inline double wrap_angle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

}  // namespace fhdrl
