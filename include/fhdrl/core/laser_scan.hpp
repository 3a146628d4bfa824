#pragma once
/// A planar laser scan (sensor_msgs/LaserScan semantics, REP-117: no return = +infinity).
#include <cmath>
#include <limits>
#include <vector>

namespace fhdrl {

struct LaserScan {
  double angle_min = 0.0;        ///< radians, robot frame, angle of beam 0
  double angle_increment = 0.0;  ///< radians between beams
  double range_min = 0.12;       ///< metres
  double range_max = 3.5;        ///< metres
  std::vector<float> ranges;     ///< metres; +inf where a beam hit nothing within range_max

  static constexpr float kNoHit = std::numeric_limits<float>::infinity();
  static bool is_hit(float r) { return std::isfinite(r); }
  /// Beam angle in the robot frame, radians.
  double angle(std::size_t i) const { return angle_min + angle_increment * static_cast<double>(i); }
  std::size_t size() const { return ranges.size(); }
};

}  // namespace fhdrl
