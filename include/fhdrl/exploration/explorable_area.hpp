#pragma once
/// The ground truth an exploration run is measured against: the free space the robot can reach.
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/types.hpp>
#include <fhdrl/planning/inflation.hpp>

#include <cstdint>
#include <vector>

namespace fhdrl {

/// The ground truth as the simulator's walls see it: `ground_truth` with its unknown cells occupied
/// when unknown_is_solid, unchanged otherwise.
OccupancyGrid solid_ground_truth(const OccupancyGrid& ground_truth, bool unknown_is_solid);

/// An 8-connected patch of explorable cells that a map does not know as free (map frame): cells it
/// never saw (unknown) and cells it marks occupied where the world is free (a pose error's smear, a
/// moving obstacle's mark).
struct MissedPatch {
  Vec2 centroid{0.0, 0.0};  ///< mean of the cell centres, metres
  int cells = 0;
  int marked_occupied = 0;  ///< of the cells, those the map marks occupied (the rest are unknown)
  double area_m2 = 0.0;
};

/// What a set of missed patches adds up to, square metres.
struct MissedTotals {
  double area_m2 = 0.0;             ///< all of it
  double unknown_m2 = 0.0;          ///< cells the map never saw
  double marked_occupied_m2 = 0.0;  ///< cells the map marks occupied
};
MissedTotals missed_totals(const std::vector<MissedPatch>& patches);

/// Free ground-truth cells that count towards the exploration rate. A cell counts when it is
/// free and lies within the robot's body reach of a cell its centre can reach from the start:
/// centre cells are the costmap cells below inscribed cost (the same rule the planner obeys), 8-connected
/// from the start; the reach is inscribed_radius plus one cell, so the strips along walls count but rooms
/// behind gaps narrower than the robot do not. A cell within that reach counts only in sight of the
/// centre (the straight line to it crosses free cells alone), so the reach never passes through a
/// wall thinner than the extra cell.
class ExplorableArea {
 public:
  /// Computes the area from the ground truth (cells, map frame) and the start pose (map frame, metres).
  /// With unknown_is_solid (the simulator's sim.treat_unknown_as_solid, on by default) the ground
  /// truth's unknown cells are walls, as the simulator builds them: a scanned map's free ray streaks
  /// into unknown space are then one or two cells wide between walls, too narrow for the robot.
  /// Throws ParameterError when the start's cell is not traversable.
  ExplorableArea(const OccupancyGrid& ground_truth, const Pose2& start, const InflationConfig& inflation,
                 bool unknown_is_solid = true);

  /// Row-major mask over the ground truth's cells: 1 where the cell counts.
  const std::vector<std::uint8_t>& mask() const { return mask_; }
  /// Number of cells that count.
  std::size_t cell_count() const { return count_; }
  /// Area that counts, square metres.
  double area_m2() const;
  /// Percentage (0..100) of the counted cells that `explored` (same geometry) knows as free.
  double exploration_rate(const OccupancyGrid& explored) const;
  /// Where the rest is: the counted cells that `explored` (same geometry) does not know as free
  /// (unknown or occupied there), as 8-connected patches, largest first (ties: lower first cell in
  /// row-major order first).
  std::vector<MissedPatch> missed_patches(const OccupancyGrid& explored) const;

  /// Incremental exploration_rate: updates the count of counted cells known as free from the cells
  /// of `explored` (same geometry) inside `changed` (cells), which must hold every cell changed
  /// since the last call; the first call's reference is an all-unknown map, as a mapper starts.
  void track(const OccupancyGrid& explored, const CellRect& changed);
  /// Percentage (0..100) of the counted cells known as free at the last track(); equal to
  /// exploration_rate() of that map, at the cost of the changed cells instead of the whole grid.
  double tracked_rate() const;

 private:
  GridGeometry geometry_;
  std::vector<std::uint8_t> mask_;
  std::size_t count_ = 0;
  std::vector<std::uint8_t> known_;  ///< 1 where a counted cell was known free at the last track()
  std::size_t known_count_ = 0;
};

}  // namespace fhdrl
