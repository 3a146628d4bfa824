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

}  // namespace fhdrl
