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
  // Physical ranges: a ground robot, not a typo (1e308 m would overflow the footprint maths).
  require(positive(length) && length <= 10.0, "robot.length", "in (0, 10] metres", length);
  require(positive(width) && width <= 10.0, "robot.width", "in (0, 10] metres", width);
  require(positive(mass) && mass <= 10000.0, "robot.mass", "in (0, 10000] kg", mass);
  require(positive(footprint_radius) && footprint_radius <= 10.0, "robot.footprint_radius", "in (0, 10] metres",
          footprint_radius);
  // 1e-3: the default rounds 0.2077 up; a radius a millimetre short of the box is still a typo.
  require(footprint_radius + 1e-3 >= circumscribed_radius(), "robot.footprint_radius",
          ">= the circumscribed radius of robot.length x robot.width (" + format_fixed(circumscribed_radius(), 3) +
              " m)",
          footprint_radius);
  require(positive(max_v) && max_v <= 10.0, "robot.max_v", "in (0, 10] m/s", max_v);
  require(positive(max_omega) && max_omega <= 20.0, "robot.max_omega", "in (0, 20] rad/s", max_omega);
  require(positive(max_accel_v) && max_accel_v <= 100.0, "robot.max_accel_v", "in (0, 100] m/s^2", max_accel_v);
  require(positive(max_accel_omega) && max_accel_omega <= 100.0, "robot.max_accel_omega", "in (0, 100] rad/s^2",
          max_accel_omega);
}

}  // namespace fhdrl
