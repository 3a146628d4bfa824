#pragma once
// The beam model both backends share (mapper.hpp's file comment), so they differ only in how
// they trace rays and store cells.
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/types.hpp>
#include <fhdrl/mapping/mapper.hpp>

#include <cmath>

namespace fhdrl::mapping_detail {

/// OctoMap's conversion, kept in float so both backends add bit-identical increments.
inline float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

/// Calls on_beam(hit_end, free_end, is_hit, beam) for every usable beam (map frame, metres):
///  - free_end is where the beam's free space ends: a hit's measured endpoint pushed hit_extension
///    along the beam, or the range_max point of a no-hit;
///  - hit_end is the point whose cell a hit marks: free_end pushed a further hit_offset (equal to
///    free_end when hit_offset is 0, and for a no-hit);
///  - beam is its index in scan.ranges.
template <class OnBeam>
void for_each_beam(const LaserScan& scan, const Pose2& pose, double hit_extension, double hit_offset,
                   OnBeam&& on_beam) {
  const double range_max = scan.range_max;
  const Vec2 origin = pose.position();
  // One sin/cos pair per scan; beam directions follow by rotation (error ~1e-14 after 360 beams).
  const double first = pose.yaw + scan.angle_min;
  double c = std::cos(first), s = std::sin(first);
  const double ci = std::cos(scan.angle_increment), si = std::sin(scan.angle_increment);
  for (std::size_t beam = 0; beam < scan.ranges.size(); ++beam) {
    const float r = scan.ranges[beam];
    const Vec2 dir(c, s);
    const double next_c = c * ci - s * si;
    s = s * ci + c * si;
    c = next_c;
    if (std::isnan(r) || r < scan.range_min) continue;
    if (std::isfinite(r) && r <= range_max) {
      // free_range + 0.0 is free_range exactly: with no offset both points are the same bits.
      const double free_range = static_cast<double>(r) + hit_extension;
      on_beam(Vec2(origin + (free_range + hit_offset) * dir), Vec2(origin + free_range * dir), true, beam);
    } else if (std::isfinite(range_max) && range_max > 0.0) {
      const Vec2 end(origin + range_max * dir);
      on_beam(end, end, false, beam);
    }
  }
}

/// How far beyond its measured range a hit is marked: two standard deviations of the range noise
/// the sensor model assumes, so that a wall's face, which noisy returns straddle, is marked on its
/// far side and the cell in front of it keeps more misses than hits.
inline double hit_offset(const MapperConfig& config) { return 2.0 * config.range_noise_stddev; }

inline void validate_geometry(const GridGeometry& g) {
  require(g.width > 0, "geometry.width", "> 0", g.width);
  require(g.height > 0, "geometry.height", "> 0", g.height);
  require(g.resolution > 0.0 && std::isfinite(g.resolution), "geometry.resolution", "a positive finite number",
          g.resolution);
}

}  // namespace fhdrl::mapping_detail
