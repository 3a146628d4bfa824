#pragma once
/// Costmap inflation with the semantics of Nav2's costmap_2d InflationLayer over a static layer.
///
/// Static layer: occupied cells (OccupancyGrid::classify) -> 254 lethal, unknown -> 255, free -> 0.
/// Inflation: d = Euclidean distance in cells from a cell centre to the nearest lethal cell centre
/// (exact: its square is computed in integers); cells with d <= ceil(inflation_radius / resolution) get
///   d == 0                              -> 254 (lethal)
///   d * resolution <= inscribed_radius  -> 253 (inscribed)
///   else  (unsigned char)(252 * exp(-cost_scaling_factor * (d * resolution - inscribed_radius)))
/// and take max(old, cost); an unknown cell takes the cost only when it is >= 253
/// (inflate_unknown = false, Nav2's default) or > 0 (inflate_unknown = true), else stays 255.
/// Like Nav2, the cut-off is in whole cells (ceil), so it can reach up to one cell past inflation_radius.
#include <fhdrl/core/costmap.hpp>
#include <fhdrl/core/occupancy_grid.hpp>

#include <cstdint>
#include <vector>

namespace fhdrl {

struct InflationConfig {
  /// metres. Nav2 takes the footprint's inscribed radius; our default 0.21 m is deliberately the
  /// circumscribed disc of the waffle_pi footprint (281 x 306 mm: half-diagonal ~0.208 m), so a
  /// cell below 253 is collision-free for the robot centre in any orientation (conservative for
  /// planning; the true inscribed radius would be 0.14 m).
  double inscribed_radius = 0.21;
  double inflation_radius = 0.55;    ///< metres; Nav2 default
  double cost_scaling_factor = 3.0;  ///< 1/metres; turtlebot3_navigation2's value (Nav2 default 10): gentler slope
  bool inflate_unknown = false;      ///< Nav2 default
  /// Throws ParameterError naming the field unless radii >= 0, inflation_radius >= inscribed_radius,
  /// cost_scaling_factor >= 0, all finite.
  void validate() const;
};

/// Nav2 costmap (cells, same geometry as `grid`) inflated around the grid's occupied cells.
Costmap inflate(const OccupancyGrid& grid, const InflationConfig& config);
/// Same, writing into `out` and reusing its storage (no allocation of `out` when the geometry is
/// unchanged; the distance-transform scratch is per call: keep a CostmapInflater in hot loops).
void inflate(const OccupancyGrid& grid, const InflationConfig& config, Costmap& out);

/// Reusable inflation: keeps the cost table and the distance-transform buffers between calls, so
/// repeated inflation of same-sized grids (every exploration step) allocates nothing.
class CostmapInflater {
 public:
  /// Validates the config (ParameterError).
  explicit CostmapInflater(const InflationConfig& config);
  /// Inflates `grid` into `out` (cells, same geometry as `grid`).
  void inflate(const OccupancyGrid& grid, Costmap& out);
  /// Brings `out` up to date after `grid` changed only inside `changed` (cells), recomputing just
  /// the cells within the inflation radius of it; `out` must hold this inflater's costmap of the
  /// grid as it was before (an all-unknown grid's costmap is all 255). Equal to inflate() of the
  /// whole grid. Falls back to inflate() when the geometries differ.
  void inflate_region(const OccupancyGrid& grid, const CellRect& changed, Costmap& out);
  /// Nav2's cost at a distance to the nearest obstacle, in cells, for a grid of this resolution
  /// (metres/cell), ignoring the cut-off; distance 0 is lethal.
  static std::uint8_t cost_at_distance(double distance_cells, double resolution, const InflationConfig& config);
  const InflationConfig& config() const { return config_; }

 private:
  void prepare_costs(double resolution);
  /// Recomputes the costs of the cells in `write` from the grid around it.
  void recompute(const OccupancyGrid& grid, const CellRect& write, Costmap& out);

  InflationConfig config_;
  double table_resolution_ = -1.0;
  int cell_radius_ = 0;                        // ceil(inflation_radius / resolution), cells
  std::vector<std::uint8_t> cost_by_squared_;  // index: squared cell distance, up to cell_radius_^2
  std::vector<std::uint8_t> mask_;             // 0 at lethal cells, 1 elsewhere, over the read window
  std::vector<std::int64_t> distance_;         // squared distance to the nearest lethal cell, cells²
  std::vector<std::int64_t> envelope_cells_;   // scratch of the distance transform
  std::vector<double> envelope_breaks_;
};

}  // namespace fhdrl
