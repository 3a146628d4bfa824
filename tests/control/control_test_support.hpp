#pragma once
// Test-only helpers: a brute-force Nav2-style inflation (independent of planning's inflate()) and a
// unicycle simulation that checks the footprint and the command limits at every step.
#include <fhdrl/control/controller.hpp>
#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/costmap.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

namespace fhdrl::test {

// Cost from the distance between cell centres: lethal on obstacles, 253 within the inscribed radius,
// 252*exp(-k(d - r_in)) out to the inflation radius.
inline Costmap inflate_for_test(const OccupancyGrid& grid, double inscribed = 0.21, double inflation = 0.55,
                                double k = 3.0) {
  const GridGeometry& g = grid.geometry;
  Costmap cm(g, 0);
  const int reach = static_cast<int>(std::ceil(inflation / g.resolution));
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      if (grid.is_unknown({x, y})) {
        cm.at({x, y}) = Costmap::kNoInformation;
        continue;
      }
      if (grid.is_occupied({x, y})) {
        cm.at({x, y}) = Costmap::kLethal;
        continue;
      }
      double best = 1e9;
      for (int yy = std::max(0, y - reach); yy <= std::min(g.height - 1, y + reach); ++yy)
        for (int xx = std::max(0, x - reach); xx <= std::min(g.width - 1, x + reach); ++xx)
          if (grid.is_occupied({xx, yy})) best = std::min(best, g.resolution * std::hypot(xx - x, yy - y));
      std::uint8_t v = 0;
      if (best <= inscribed)
        v = Costmap::kInscribed;
      else if (best <= inflation)
        v = static_cast<std::uint8_t>(252.0 * std::exp(-k * (best - inscribed)));
      cm.at({x, y}) = v;
    }
  return cm;
}

// Smallest distance from p to any lethal cell's square (metres), searched exhaustively.
inline double distance_to_lethal(const Costmap& cm, const Vec2& p) {
  const GridGeometry& g = cm.geometry;
  double best = 1e9;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      if (cm.at({x, y}) != Costmap::kLethal) continue;
      const double x0 = g.origin.x() + x * g.resolution, y0 = g.origin.y() + y * g.resolution;
      const double dx = std::max({x0 - p.x(), 0.0, p.x() - x0 - g.resolution});
      const double dy = std::max({y0 - p.y(), 0.0, p.y() - y0 - g.resolution});
      best = std::min(best, std::hypot(dx, dy));
    }
  return best;
}

// Smallest distance from the waffle_pi's box (0.281 x 0.306 m, centred) at `pose` to any lethal
// cell's square (metres), by densely sampling the box's outline: 0 where the outline lies in a cell.
// The simulator counts a contact below 0.02 m (Box2D's two 1 cm polygon skins).
inline double box_distance_to_lethal(const Costmap& cm, const Pose2& pose, double length = 0.281,
                                     double width = 0.306) {
  double best = 1e9;
  const double hx = 0.5 * length, hy = 0.5 * width, c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const int n = 60;
  for (int side = 0; side < 4; ++side)
    for (int i = 0; i <= n; ++i) {
      const double u = -1.0 + 2.0 * i / n;
      const double ax = side == 0 ? hx : side == 1 ? -hx : u * hx;
      const double ay = side == 2 ? hy : side == 3 ? -hy : u * hy;
      best = std::min(best, distance_to_lethal(cm, Vec2(pose.x + c * ax - s * ay, pose.y + s * ax + c * ay)));
    }
  return best;
}

struct DriveResult {
  ControlOutput::Status last_status = ControlOutput::Status::Running;
  Pose2 pose;
  double time = 0.0;
  int blocked_steps = 0;
  int rotate_steps = 0;
  double min_clearance = 1e9;  // metres between the footprint centre and the nearest lethal square
  double min_box_clearance = 1e9;  // metres between the box's outline and the nearest lethal square
  int first_blocked_step = -1;
};

struct Limits {
  double v = 0.26, w = 1.82, a = 2.5, alpha = 3.2;
};

// Integrates x += v cos(theta) dt ... at 100 Hz, calling the controller at 20 Hz, until the goal is
// reached or max_time passes. Asserts the footprint and the limits on the way.
template <class C>
DriveResult drive(C& controller, const Costmap& cm, Pose2 pose, double max_time, bool stop_when_blocked = false,
                  const LaserScan* scan = nullptr, Limits lim = {}) {
  DriveResult r;
  Twist cmd;
  const double dt = 0.01, control_dt = 0.05;
  int step = 0;
  for (double t = 0.0; t < max_time; t += control_dt, ++step) {
    ControlInput in;
    in.pose = pose;
    in.velocity = cmd;
    in.costmap = &cm;
    in.scan = scan;
    in.dt = control_dt;
    in.time = t;
    const ControlOutput out = controller.compute(in);
    r.last_status = out.status;
    if (out.status == ControlOutput::Status::GoalReached) break;
    if (out.status == ControlOutput::Status::Blocked) {
      ++r.blocked_steps;
      if (r.first_blocked_step < 0) r.first_blocked_step = step;
      EXPECT_EQ(out.command.v, 0.0);
      EXPECT_EQ(out.command.omega, 0.0);
      cmd = out.command;
      if (stop_when_blocked) break;
      continue;
    }
    EXPECT_LE(std::abs(out.command.v), lim.v + 1e-12) << "t=" << t;
    EXPECT_LE(std::abs(out.command.omega), lim.w + 1e-12) << "t=" << t;
    EXPECT_LE(std::abs(out.command.v - cmd.v), lim.a * control_dt + 1e-9) << "t=" << t;
    EXPECT_LE(std::abs(out.command.omega - cmd.omega), lim.alpha * control_dt + 1e-9) << "t=" << t;
    if (out.command.v == 0.0 && out.command.omega != 0.0) ++r.rotate_steps;
    cmd = out.command;
    for (int k = 0; k < 5; ++k) {
      pose.x += cmd.v * std::cos(pose.yaw) * dt;
      pose.y += cmd.v * std::sin(pose.yaw) * dt;
      pose.yaw = wrap_angle(pose.yaw + cmd.omega * dt);
      const Cell c = cm.geometry.cell_of(pose.position());
      EXPECT_TRUE(cm.geometry.contains(c));
      if (cm.geometry.contains(c)) {
        EXPECT_LT(cm.at(c), Costmap::kInscribed) << "t=" << t;
      }
      const double clearance = distance_to_lethal(cm, pose.position());
      r.min_clearance = std::min(r.min_clearance, clearance);
      if (clearance < 0.3) r.min_box_clearance = std::min(r.min_box_clearance, box_distance_to_lethal(cm, pose));
    }
    r.time = t;
  }
  r.pose = pose;
  if (std::getenv("FHDRL_DEBUG_DRIVE"))
    std::cerr << "drive: t=" << r.time << " pose=" << pose.x << "," << pose.y << "," << pose.yaw
              << " blocked=" << r.blocked_steps << " first_blocked=" << r.first_blocked_step
              << " rotate=" << r.rotate_steps << " min_clearance=" << r.min_clearance
              << " min_box_clearance=" << r.min_box_clearance << "\n";
  return r;
}

}  // namespace fhdrl::test
