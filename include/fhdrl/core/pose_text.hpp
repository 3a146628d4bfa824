#pragma once
/// Poses written as text on command lines: "X,Y,YAW" (metres, metres, radians, map frame).
#include <fhdrl/core/types.hpp>

#include <string>

namespace fhdrl {

/// Parses "X,Y,YAW" (finite numbers, nothing after them); throws ParameterError naming `field`.
Pose2 parse_pose(const std::string& text, const std::string& field);

}  // namespace fhdrl
