#pragma once
/// Information gain of a viewpoint: the unknown area a 360° lidar would see from it on the current
/// map, by ray casting (González-Baños & Latombe's measure, not a kernel around a centroid).
#include <fhdrl/core/costmap.hpp>

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace fhdrl {

struct InformationGainConfig {
  double range_m = 3.5;  ///< the lidar's range, metres (> 0)
  int rays = 360;        ///< rays over a full turn (>= 8)

  /// Throws ParameterError naming the field and value.
  void validate() const;
};

/// Ray casts from viewpoints on a costmap and caches the results per viewpoint cell. A cached gain
/// is kept until the costmap changes within range of its viewpoint: refresh() compares the costmap
/// with the one of the previous call and forgets the gains near what changed.
class InformationGain {
 public:
  /// Throws ParameterError for a bad config.
  explicit InformationGain(const InformationGainConfig& config = {});

  /// Square metres of unknown (255) cells the rays from the centre of `viewpoint` reach within
  /// range_m: a ray passes free, inflated, inscribed and unknown cells and stops at the first lethal
  /// (254) cell or at the grid's edge; each cell counts once. Not cached.
  double visible_unknown_m2(const Costmap& costmap, Cell viewpoint);

  /// Makes the cache valid for `costmap`: drops every gain whose viewpoint lies within range_m (plus
  /// a cell) of a cell whose value differs from the previous refresh() (all of them when the
  /// geometry changed). Cost: one pass over the grid.
  void refresh(const Costmap& costmap);
  /// visible_unknown_m2 through the cache; call refresh() first whenever the costmap may have changed.
  double cached(const Costmap& costmap, Cell viewpoint);

  /// Gains computed (cache misses) since construction, for tests and benchmarks.
  std::size_t computed() const { return computed_; }
  const InformationGainConfig& config() const { return config_; }

 private:
  InformationGainConfig config_;
  std::vector<std::uint32_t> seen_;  ///< stamp per cell: counted in the current cast
  std::uint32_t stamp_ = 0;
  std::vector<std::uint8_t> previous_;  ///< costmap of the last refresh()
  GridGeometry previous_geometry_;
  std::unordered_map<std::size_t, double> cache_;  ///< viewpoint cell index -> m²
  std::size_t computed_ = 0;
};

}  // namespace fhdrl
