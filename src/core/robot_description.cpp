#include <fhdrl/core/error.hpp>
#include <fhdrl/core/robot_description.hpp>
#include <fhdrl/core/text.hpp>

#include <cmath>

namespace fhdrl {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

double RobotDescription::circumscribed_radius() const { return 0.5 * std::hypot(length, width); }

void RobotDescription::validate() const {
  require(positive(length), "robot.length", "> 0 metres", length);
  require(positive(width), "robot.width", "> 0 metres", width);
  require(positive(mass), "robot.mass", "> 0 kg", mass);
  require(positive(footprint_radius), "robot.footprint_radius", "> 0 metres", footprint_radius);
  // 1e-3: the default rounds 0.2077 up; a radius a millimetre short of the box is still a typo.
  require(footprint_radius + 1e-3 >= circumscribed_radius(), "robot.footprint_radius",
          ">= the circumscribed radius of robot.length x robot.width (" + format_fixed(circumscribed_radius(), 3) +
              " m)",
          footprint_radius);
  require(positive(max_v), "robot.max_v", "> 0 m/s", max_v);
  require(positive(max_omega), "robot.max_omega", "> 0 rad/s", max_omega);
  require(positive(max_accel_v), "robot.max_accel_v", "> 0 m/s^2", max_accel_v);
  require(positive(max_accel_omega), "robot.max_accel_omega", "> 0 rad/s^2", max_accel_omega);
}

}  // namespace fhdrl
