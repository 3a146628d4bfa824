#pragma once
/// A planar laser scan (sensor_msgs/LaserScan semantics, REP-117: no return within range_max =
/// +infinity, an invalid reading such as a dropped beam = NaN).
#include <cmath>
#include <limits>
#include <vector>

namespace fhdrl {

struct LaserScan {
  double angle_min = 0.0;        ///< radians, robot frame, angle of beam 0
  double angle_increment = 0.0;  ///< radians between beams
  double range_min = 0.12;       ///< metres
  double range_max = 3.5;        ///< metres
  std::vector<float> ranges;     ///< metres; +inf where a beam hit nothing within range_max, NaN where it gave no reading

  static constexpr float kNoHit = std::numeric_limits<float>::infinity();
  /// A beam that returned no reading at all (a dropout): no evidence of anything, not even of free
  /// space, so mappers skip it; controllers and the policy observation treat it as no return.
  static constexpr float kInvalid = std::numeric_limits<float>::quiet_NaN();
  static bool is_hit(float r) { return std::isfinite(r); }
  /// Beam angle in the robot frame, radians.
  double angle(std::size_t i) const { return angle_min + angle_increment * static_cast<double>(i); }
  std::size_t size() const { return ranges.size(); }
};

}  // namespace fhdrl
