#pragma once
/// The paper's frontier figure: frontier cells red, centroids green, the farthest cell yellow, the
/// radius circle blue, the robot, and the chosen goal.
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/types.hpp>
#include <fhdrl/frontier/frontier.hpp>

#include <opencv2/core.hpp>

#include <cstddef>
#include <optional>
#include <vector>

namespace fhdrl {

/// A BGR picture of grid (map frame) with each frontier drawn as above, the robot (pose in the map
/// frame, metres/radians) as a magenta disc with a heading tick, and the chosen frontier's goal
/// (its centroid if it has none) as a cyan cross with its id. scale = pixels per cell; 0 picks
/// readable_scale().
cv::Mat draw_frontier_figure(const OccupancyGrid& grid, const std::vector<Frontier>& frontiers, const Pose2& robot,
                             std::optional<std::size_t> chosen, int scale = 0);

/// The same with a tour drawn over it: a line from the robot through `tour` (map-frame points, in
/// visiting order), each stop numbered from 1.
cv::Mat draw_frontier_figure(const OccupancyGrid& grid, const std::vector<Frontier>& frontiers, const Pose2& robot,
                             std::optional<std::size_t> chosen, const std::vector<Vec2>& tour, int scale = 0);

}  // namespace fhdrl
