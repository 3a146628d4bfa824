#pragma once
/// Checks and draws robot start poses against a ground-truth map.
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/core/types.hpp>
#include <fhdrl/sim/sim_config.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fhdrl {

/// True when the footprint's circumscribed disc grown by clearance_m (metres), centred at the
/// map-frame pose, overlaps no occupied cell, nor (when unknown_as_solid) an unknown or off-map cell.
bool pose_is_free(const OccupancyGrid& grid, const Pose2& pose, const RobotDescription& robot, double clearance_m,
                  bool unknown_as_solid = true);

/// Why pose_is_free fails (the first blocking cell and its state), or nullopt when it holds.
std::optional<std::string> pose_conflict(const OccupancyGrid& grid, const Pose2& pose, const RobotDescription& robot,
                                         double clearance_m, bool unknown_as_solid = true);

/// A map-frame pose drawn by rng: a cell centre, uniform over the largest 4-connected region of
/// cells where pose_is_free holds, with a uniform yaw. Throws Error when no cell qualifies.
Pose2 random_start_pose(const OccupancyGrid& grid, const RobotDescription& robot, Rng& rng, double clearance_m = 0.1,
                        bool unknown_as_solid = true);

/// Mask (row-major, grid index) of the cells whose centre passes pose_is_free for a disc of
/// radius_m metres; 1 where free. Reuses `mask`'s storage.
void footprint_free_mask(const OccupancyGrid& grid, double radius_m, bool unknown_as_solid,
                         std::vector<std::uint8_t>& mask);

}  // namespace fhdrl
