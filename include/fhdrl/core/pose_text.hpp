#pragma once
/// Poses written as text on command lines: "X,Y,YAW" (metres, metres, radians, map frame).
#include <fhdrl/core/types.hpp>

#include <string>
#include <utility>

namespace fhdrl {

/// Parses "X,Y,YAW" (finite numbers, nothing after them); throws ParameterError naming `field`.
Pose2 parse_pose(const std::string& text, const std::string& field);

/// "A,B" as two finite numbers; ParameterError naming `field` and quoting the text otherwise.
std::pair<double, double> parse_number_pair(const std::string& text, const std::string& field);

}  // namespace fhdrl
