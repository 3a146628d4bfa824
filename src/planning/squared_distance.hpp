#pragma once
// The exact squared Euclidean distance transform of a cell window, in whole cells²: private to the
// planning module (CostmapInflater). Integers throughout, so a cell's squared distance is exact and
// indexes the inflater's cost table directly.
#include <cstdint>
#include <vector>

namespace fhdrl::planning_detail {

/// The value squared_distance_transform gives a cell of a window without obstacles.
inline constexpr std::int64_t kUnreachable = INT64_MAX / 4;

/// For a w x h window of `mask` (row-major, 0 at obstacle cells), out[i] = the squared distance
/// between cell i's centre and the nearest obstacle cell's centre, in cells², or kUnreachable
/// where the window holds no obstacle. Felzenszwalb & Huttenlocher (2012): the distance along each
/// column by two sweeps, then along each row the lower envelope of the parabolas
/// (x - p)² + column(p)².
/// `cells` and `breaks` are scratch space, kept by the caller so that no call allocates.
void squared_distance_transform(const std::uint8_t* mask, int w, int h, std::vector<std::int64_t>& out,
                                std::vector<std::int64_t>& cells, std::vector<double>& breaks);

}  // namespace fhdrl::planning_detail
