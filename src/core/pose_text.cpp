#include <fhdrl/core/error.hpp>
#include <fhdrl/core/pose_text.hpp>

#include <cmath>
#include <sstream>

namespace fhdrl {

Pose2 parse_pose(const std::string& text, const std::string& field) {
  Pose2 p;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  std::string rest;
  if (!(in >> p.x >> c1 >> p.y >> c2 >> p.yaw) || c1 != ',' || c2 != ',' || (in >> rest) || !std::isfinite(p.x) ||
      !std::isfinite(p.y) || !std::isfinite(p.yaw))
    throw ParameterError(field, "expected X,Y,YAW (metres, metres, radians; e.g. 1.5,2.0,0.0), got '" + text + "'");
  return p;
}

std::pair<double, double> parse_number_pair(const std::string& text, const std::string& field) {
  double a = 0.0, b = 0.0;
  char c = 0;
  std::istringstream in(text);
  std::string rest;
  if (!(in >> a >> c >> b) || c != ',' || (in >> rest) || !std::isfinite(a) || !std::isfinite(b))
    throw ParameterError(field, "expected two numbers A,B (e.g. 0.05,2), got '" + text + "'");
  return {a, b};
}

}  // namespace fhdrl
