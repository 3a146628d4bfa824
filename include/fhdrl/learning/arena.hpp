#pragma once
/// The training arenas of the navigation env: a walled square room with random boxes and wall
/// segments, and the uniform draw of a reachable start and goal in it.
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/core/types.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fhdrl {

struct NavEnvConfig;

/// A walled arena of the config drawn from rng (cells of config.resolution, origin (0, 0)).
OccupancyGrid make_arena(const NavEnvConfig& config, Rng& rng);

/// Draws a start pose and a goal reachable from it; reuses its buffers between draws.
class StartGoalSampler {
 public:
  /// A start uniform over the cells where a disc of `radius` metres is free, a goal in the start's
  /// 4-connected free region at a straight-line distance in [goal_min, goal_max] metres, and a
  /// uniform start yaw (map frame). False when 20 starts found no such goal.
  bool draw(const OccupancyGrid& world, double radius, double goal_min, double goal_max, Rng& rng, Pose2& start_pose,
            Vec2& goal_position);

 private:
  std::vector<std::uint8_t> free_mask_;
  std::vector<int> component_;
  std::vector<std::size_t> stack_;
};

}  // namespace fhdrl
