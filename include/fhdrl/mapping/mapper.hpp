#pragma once
/// Occupancy mapping from laser scans taken at known poses (Bayesian log-odds updates).
///
/// Both backends share one beam model so that their maps agree cell for cell:
///  - a range r with range_min <= r <= range_max is a hit: the cells the ray crosses get one miss
///    update, the endpoint cell one hit update; with range_noise_stddev σ > 0 the hit is marked at
///    r + 2σ while free space still ends at r (see MapperConfig);
///  - +inf or a finite r > range_max is a no-hit: the ray is cleared up to range_max, no endpoint;
///  - r < range_min or NaN is ignored;
///  - within one scan every cell is updated at most once and a hit beats a miss (OctoMap's
///    computeUpdate rule), so overlapping beams near the robot do not over-count;
///  - rays are clipped to the fixed grid geometry.
#include <fhdrl/core/grid_geometry.hpp>
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/types.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace fhdrl {

/// Sensor model. The probabilities default to OctoMap's so both backends agree.
struct MapperConfig {
  double prob_hit = 0.7;              ///< P(occupied | hit), in (0.5, 1)
  double prob_miss = 0.4;             ///< P(occupied | ray passed through), in (0, 0.5)
  double clamp_min = 0.1192;          ///< lower probability clamp, in (0, occupancy_threshold)
  double clamp_max = 0.971;           ///< upper probability clamp, in (occupancy_threshold, 1)
  double occupancy_threshold = 0.5;   ///< a cell is occupied when p > this
  /// Metres a hit endpoint is pushed along its beam. A ray that stops on a wall's face lands on a
  /// cell boundary, where rounding would pick the free cell in front of the wall half the time.
  double hit_extension = 1e-4;
  /// Metres of Gaussian range noise the sensor model allows for (0: exact ranges). Noisy returns
  /// from a wall straddle its face, so the free cell in front of it would take a hit from every
  /// short return and read occupied: the wall grows into the room by a cell. With σ > 0 a hit is
  /// marked 2σ beyond its measured range, and free space is still cleared only up to that range,
  /// so the cell in front takes a hit only from returns more than 2σ short (2.3 %).
  double range_noise_stddev = 0.0;

  /// Throws ParameterError naming the first field out of range and its value.
  void validate() const;
};

/// Builds an occupancy grid of a fixed geometry from scans at known poses.
class Mapper {
 public:
  virtual ~Mapper() = default;
  /// Integrates one scan taken at sensor_pose (map frame, metres/radians).
  virtual void integrate(const LaserScan& scan, const Pose2& sensor_pose) = 0;
  /// The map as ROS int8 (cells, map frame): -1 never observed, 0 free (p <= threshold), 100 occupied.
  virtual const OccupancyGrid& grid() const = 0;
  /// Bounding box (cells) of the cells whose grid() value changed in the last integrate(); empty if none.
  virtual CellRect last_changed() const = 0;
  /// Whether a cell (row-major index) is free with the most evidence the clamp allows (log-odds
  /// at clamp_min): seen free by many scans, so that a hit there now means something moved in.
  virtual bool saturated_free(std::size_t index) const = 0;
  /// Sets each cell back to never observed (CellState::Unknown) or to free as after one miss
  /// (CellState::Free); an Occupied target is a ParameterError. This is how a map takes back the
  /// marks a moving obstacle left where no later beam passes. Cells off the grid are skipped.
  /// Returns the bounding box of the cells whose grid() value changed (empty if none).
  virtual CellRect reset_cells(const std::vector<std::pair<Cell, CellState>>& cells) = 0;
  /// "logodds" or "octomap".
  virtual std::string name() const = 0;
};

/// Per beam of `scan` taken at sensor_pose: the index (geometry.index) of the cell its hit marks
/// under the shared beam model (the endpoint pushed config.hit_extension along the beam), or -1 for
/// a beam that marks no cell (no hit, ignored, or off the grid). Written into `out`, resized.
void hit_cells(const LaserScan& scan, const Pose2& sensor_pose, const GridGeometry& geometry,
               const MapperConfig& config, std::vector<std::int64_t>& out);

/// A mapper by name ("logodds" | "octomap") over the given geometry (cells, metres, map frame).
/// Throws ParameterError for an unknown name, a bad config or an empty geometry.
std::unique_ptr<Mapper> make_mapper(const std::string& name, const GridGeometry& geometry,
                                    const MapperConfig& config = {});

}  // namespace fhdrl
