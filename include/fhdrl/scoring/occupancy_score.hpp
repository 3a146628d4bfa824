#pragma once
/// The paper's occupancy stochastic score O and the authors' as-coded variant.
#include <fhdrl/core/costmap.hpp>
#include <fhdrl/frontier/frontier.hpp>

#include <cstdint>

namespace fhdrl {

/// The paper's cell weight m: unknown (255) -> 0, any other Nav2 cost v -> (v + 1) / 255, so a
/// lethal cell weighs 1 and a free cell 1/255 (dimensionless).
inline double occupancy_weight(std::uint8_t v) { return v == Costmap::kNoInformation ? 0.0 : (v + 1.0) / 255.0; }

/// O = (Σ_{cells whose centre is within r of the centroid} m) / (π r²) · sech(a_f), dimensionless.
///
/// Units: the sum counts cells, so the area is also in cells, π (r / resolution)², which makes the
/// first factor the average weight the paper describes. r is the frontier's radius_m, but at least
/// one resolution (a one-cell or one-row-of-two frontier has r = 0 or r = res/2, and the paper's
/// formula would divide by zero). Because a small discrete disc can hold more cell centres than
/// π (r/res)², the average is clamped to 1. a_f is the frontier's length_m in metres, as the paper
/// states it. Cells of the disc off the costmap count as unknown (weight 0).
double occupancy_score(const Frontier& frontier, const Costmap& costmap);

/// The authors' ROS 2 code's occupancy term O' (docs/design/references.md), without its sech factor: Σ (v + 1) /
/// 25.5 over the raw costmap values (unknown 255 is not remapped there) of the cells within r of the
/// centroid in the quarter disc x >= centroid cell x, y >= centroid cell y (the quadrant a loop from
/// the centroid towards +x and +y visits), divided by π (r / resolution)²; r is guarded to at least
/// one resolution where the code divides by zero. Dimensionless.
double occupancy_term_as_coded(const Frontier& frontier, const Costmap& costmap);

}  // namespace fhdrl
