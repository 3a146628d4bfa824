#pragma once
// Test-only: a synthetic 2D world of circles and line segments, and a 360-beam lidar ray cast
// against it (the exact intersections, independent of the simulator's grid walk).
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/types.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace fhdrl::test {

// A synthetic world in the map frame: circles and line segments a 360-beam lidar can hit.
struct Circle {
  Vec2 centre;
  double radius;
};
struct Segment {
  Vec2 a, b;
};
struct World {
  std::vector<Circle> circles;
  std::vector<Segment> segments;
  // A thick wall: the rectangle from a to b, `thickness` to the left of a -> b.
  void add_wall(const Vec2& a, const Vec2& b, double thickness) {
    const Vec2 along = (b - a).normalized();
    const Vec2 side = Vec2(-along.y(), along.x()) * thickness;
    segments.push_back({a, b});
    segments.push_back({b, b + side});
    segments.push_back({b + side, a + side});
    segments.push_back({a + side, a});
  }
};

inline double cross(const Vec2& p, const Vec2& q) { return p.x() * q.y() - p.y() * q.x(); }

// Ray-casts 360 beams (angle_min 0, increment 2 pi / 360, range 0.12 .. 3.5) from `sensor`.
// `hit_by`, if given, receives per beam the index of the object hit: circles first, then
// segments; -1 where the beam hit nothing within range_max (range +inf).
inline LaserScan cast(const World& world, const Pose2& sensor, std::vector<int>* hit_by = nullptr) {
  LaserScan scan;
  scan.angle_min = 0.0;
  scan.angle_increment = 2.0 * M_PI / 360.0;
  scan.range_min = 0.12;
  scan.range_max = 3.5;
  scan.ranges.assign(360, LaserScan::kNoHit);
  if (hit_by) hit_by->assign(360, -1);
  const Vec2 o = sensor.position();
  for (std::size_t i = 0; i < 360; ++i) {
    const double a = sensor.yaw + scan.angle(i);
    const Vec2 d(std::cos(a), std::sin(a));
    double nearest = std::numeric_limits<double>::infinity();
    int who = -1;
    for (std::size_t k = 0; k < world.circles.size(); ++k) {
      // |o + t d - c|^2 = r^2  ->  t = -b - sqrt(b^2 - (|o - c|^2 - r^2)), b = d . (o - c)
      const Vec2 oc = o - world.circles[k].centre;
      const double b = d.dot(oc);
      const double disc = b * b - (oc.squaredNorm() - world.circles[k].radius * world.circles[k].radius);
      if (disc < 0.0) continue;
      const double t = -b - std::sqrt(disc);
      if (t > 0.0 && t < nearest) {
        nearest = t;
        who = static_cast<int>(k);
      }
    }
    for (std::size_t k = 0; k < world.segments.size(); ++k) {
      // o + t d = a + u (b - a), u in [0, 1]
      const Vec2 e = world.segments[k].b - world.segments[k].a;
      const double den = cross(d, e);
      if (std::abs(den) < 1e-12) continue;
      const Vec2 ao = world.segments[k].a - o;
      const double t = cross(ao, e) / den, u = cross(ao, d) / den;
      if (t > 0.0 && u >= 0.0 && u <= 1.0 && t < nearest) {
        nearest = t;
        who = static_cast<int>(world.circles.size() + k);
      }
    }
    if (nearest <= scan.range_max) {
      scan.ranges[i] = static_cast<float>(nearest);
      if (hit_by) (*hit_by)[i] = who;
    }
  }
  return scan;
}

}  // namespace fhdrl::test
