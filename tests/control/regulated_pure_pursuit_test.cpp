#include "control/control_test_support.hpp"

#include <fhdrl/control/regulated_pure_pursuit.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/planning/astar.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace fhdrl {
namespace {

using test::drive;
using test::inflate_for_test;

// Rows of '#' with free rectangles carved in (cell ranges inclusive), top row first.
OccupancyGrid carve(int w, int h, const std::vector<CellRect>& free_rects) {
  std::vector<std::string> rows(h, std::string(w, '#'));
  for (const CellRect& r : free_rects)
    for (int y = r.y0; y <= r.y1; ++y)
      for (int x = r.x0; x <= r.x1; ++x) rows[h - 1 - y][x] = '.';
  std::string text;
  for (const auto& row : rows) text += row + "\n";
  return grid_from_ascii(text, 0.05);
}

// A corridor 1.1 m wide (cells y 1..22) and 4.2 m long.
OccupancyGrid straight_corridor() { return carve(84, 24, {{1, 1, 82, 22}}); }

TEST(RegulatedPurePursuit, FollowsStraightCorridorToGoal) {
  const Costmap cm = inflate_for_test(straight_corridor());
  AStarPlanner planner;
  const Vec2 goal(3.8, 0.6);
  const PlanResult plan = planner.plan(cm, Vec2(0.4, 0.6), goal);
  ASSERT_TRUE(plan.ok());
  RegulatedPurePursuit rpp;
  rpp.set_path(plan.path);
  const test::DriveResult r = drive(rpp, cm, Pose2{0.4, 0.6, 0.0}, 40.0);
  EXPECT_EQ(r.last_status, ControlOutput::Status::GoalReached);
  EXPECT_EQ(r.blocked_steps, 0);
  EXPECT_LT((r.pose.position() - goal).norm(), rpp.config().goal_tolerance);
  EXPECT_GE(r.min_clearance, 0.21);
  // 3.4 m at no more than 0.26 m/s, stopping up to 0.25 m early.
  EXPECT_GE(r.time, (3.4 - 0.25) / 0.26 - 0.1);
}

TEST(RegulatedPurePursuit, FollowsLShapedCorridorToGoal) {
  // Horizontal leg x 0.2..3.2, y 0.2..1.2; vertical leg x 2.2..3.2 up to y 3.8.
  const Costmap cm = inflate_for_test(carve(80, 80, {{4, 4, 63, 23}, {44, 4, 63, 75}}));
  AStarPlanner planner;
  const Vec2 goal(2.7, 3.4);
  const PlanResult plan = planner.plan(cm, Vec2(0.5, 0.7), goal);
  ASSERT_TRUE(plan.ok());
  RegulatedPurePursuit rpp;
  rpp.set_path(plan.path);
  const test::DriveResult r = drive(rpp, cm, Pose2{0.5, 0.7, 0.0}, 80.0);
  EXPECT_EQ(r.last_status, ControlOutput::Status::GoalReached);
  EXPECT_EQ(r.blocked_steps, 0);
  EXPECT_LT((r.pose.position() - goal).norm(), rpp.config().goal_tolerance);
  EXPECT_GE(r.min_clearance, 0.21);
}

TEST(RegulatedPurePursuit, RotatesInPlaceWhenFacingAway) {
  const Costmap cm = inflate_for_test(straight_corridor());
  RegulatedPurePursuit rpp;
  rpp.set_path({Vec2(0.6, 0.6), Vec2(3.0, 0.6)});
  ControlInput in;
  in.pose = Pose2{0.6, 0.6, M_PI};
  in.costmap = &cm;
  const ControlOutput first = rpp.compute(in);
  EXPECT_TRUE(rpp.last_rotated_to_heading());
  EXPECT_EQ(first.command.v, 0.0);
  EXPECT_NE(first.command.omega, 0.0);
  const test::DriveResult r = drive(rpp, cm, Pose2{0.6, 0.6, M_PI}, 40.0);
  EXPECT_GT(r.rotate_steps, 0);
  EXPECT_EQ(r.last_status, ControlOutput::Status::GoalReached);
  EXPECT_GE(r.min_clearance, 0.21);
}

TEST(RegulatedPurePursuit, PathIntoWallIsBlockedBeforeContact) {
  const Costmap cm = inflate_for_test(carve(84, 24, {{1, 1, 39, 22}, {41, 1, 82, 22}}));  // wall at x 2.0..2.05
  RegulatedPurePursuit rpp;
  rpp.set_path({Vec2(0.4, 0.6), Vec2(3.5, 0.6)});
  const test::DriveResult r = drive(rpp, cm, Pose2{0.4, 0.6, 0.0}, 25.0);
  EXPECT_EQ(r.last_status, ControlOutput::Status::Blocked);
  EXPECT_GE(r.first_blocked_step, 0);
  EXPECT_GE(r.min_clearance, 0.21);        // the disc never touched the wall
  EXPECT_LT(r.pose.x + 0.21, 2.0);
  EXPECT_GT(r.pose.x, 1.3);                // it did drive up towards the wall first
}

// Scenario I, seed 7, before the fix: the robot stood 0.30 m from a wall, its heading 0.7 rad off the
// path toward the wall (below the 0.785 rad spin threshold). Its first step off a standstill barely
// curves, so it ran into the wall's band within the check's horizon: Blocked, and being still it
// never turned, until every goal was given up at 44 % explored.
TEST(RegulatedPurePursuit, BlockedWhileFacingOffPathTurnsTowardTheCarrotInstead) {
  const Costmap cm = inflate_for_test(straight_corridor());  // top wall's cells start at y = 1.15
  RegulatedPurePursuit rpp;
  const double y = 1.15 - 0.23;
  rpp.set_path({Vec2(0.6, y), Vec2(3.5, y)});
  ControlInput in;
  in.pose = Pose2{0.6, y, 0.7};
  in.costmap = &cm;
  const ControlOutput first = rpp.compute(in);
  EXPECT_FALSE(rpp.last_rotated_to_heading());  // 0.7 rad: below the spin threshold
  EXPECT_EQ(first.status, ControlOutput::Status::Running);
  EXPECT_EQ(first.command.v, 0.0);
  EXPECT_LT(first.command.omega, 0.0);  // away from the wall, toward the path's bearing
  const test::DriveResult r = drive(rpp, cm, Pose2{0.6, y, 0.7}, 40.0);
  EXPECT_EQ(r.last_status, ControlOutput::Status::GoalReached);
  EXPECT_EQ(r.blocked_steps, 0);
  EXPECT_GE(r.min_clearance, 0.21);
}

// Issue 15: the simulator collides the 0.281 x 0.306 m box with a contact at 2 cm (Box2D's polygon
// skins), its corners reach 0.228 m from the centre, beyond the 0.21 m disc every check used. A robot
// 0.22 m from a wall, parallel to it (disc clear), whose path runs back the other way, spun on the
// spot: its corners swept to 0.0123 m from the wall, a static contact in the simulator.
TEST(RegulatedPurePursuit, DoesNotSpinItsBoxCornersIntoAWall) {
  const Costmap cm = inflate_for_test(straight_corridor());  // top wall's cells start at y = 1.15
  const double y = 1.15 - 0.22;
  ASSERT_GE(test::distance_to_lethal(cm, Vec2(2.0, y)), 0.21);                 // the disc is clear
  ASSERT_GE(test::box_distance_to_lethal(cm, Pose2{2.0, y, 0.0}), 0.02);       // and so is the box
  ASSERT_LT(test::box_distance_to_lethal(cm, Pose2{2.0, y, 0.74}), 0.02);      // not turned 42.6 degrees
  RegulatedPurePursuit rpp;
  rpp.set_path({Vec2(2.0, y), Vec2(0.5, y)});
  const test::DriveResult r = drive(rpp, cm, Pose2{2.0, y, 0.0}, 10.0);
  EXPECT_GE(r.min_box_clearance, 0.02);
  EXPECT_GE(r.min_clearance, 0.21);
}

// The same robot, its carrot 0.7 rad off toward the wall and its forward arc blocked: it turned to the
// carrot without checking the turn (the new "align with the carrot" branch).
TEST(RegulatedPurePursuit, AligningWithTheCarrotKeepsTheBoxCornersOff) {
  const Costmap cm = inflate_for_test(straight_corridor());
  const double y = 1.15 - 0.22;
  RegulatedPurePursuit rpp;
  // A path that heads 0.7 rad up toward the wall, then along it.
  rpp.set_path({Vec2(2.0, y), Vec2(2.0 + 0.3 * std::cos(0.7), y + 0.3 * std::sin(0.7)), Vec2(3.5, 1.1)});
  const test::DriveResult r = drive(rpp, cm, Pose2{2.0, y, 0.0}, 5.0);
  EXPECT_GE(r.min_box_clearance, 0.02);
}

LaserScan scan_with_hit(double angle, float range) {
  LaserScan scan;
  scan.angle_min = -M_PI;
  scan.angle_increment = 2.0 * M_PI / 360.0;
  scan.ranges.assign(360, LaserScan::kNoHit);
  scan.ranges[static_cast<std::size_t>(std::lround((angle + M_PI) / scan.angle_increment))] = range;
  return scan;
}

TEST(RegulatedPurePursuit, ScanEmergencyStopOnlyForObstaclesAhead) {
  RegulatedPurePursuit rpp;
  rpp.set_path({Vec2(0.0, 0.0), Vec2(3.0, 0.0)});
  ControlInput in;
  in.velocity = {0.2, 0.0};
  const LaserScan ahead = scan_with_hit(0.0, 0.28f);      // 0.07 m beyond the 0.21 m disc
  const LaserScan aside = scan_with_hit(M_PI / 2, 0.28f);
  const LaserScan far = scan_with_hit(0.0, 0.4f);
  in.scan = &ahead;
  EXPECT_EQ(rpp.compute(in).status, ControlOutput::Status::Blocked);
  in.scan = &aside;
  EXPECT_EQ(rpp.compute(in).status, ControlOutput::Status::Running);
  in.scan = &far;
  EXPECT_EQ(rpp.compute(in).status, ControlOutput::Status::Running);
}

TEST(RegulatedPurePursuit, CurvatureRegulationMatchesHandValues) {
  // Path at 30 degrees; v = 0.2 gives look-ahead 0.3 m, carrot (0.3 cos30, 0.3 sin30),
  // curvature 2*0.15/0.09 = 10/3, radius 0.3 < 0.9 so v = 0.26 * 0.3 / 0.9.
  RegulatedPurePursuit rpp;
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  rpp.set_path({Vec2(0.0, 0.0), Vec2(5.0 * c, 5.0 * s)});
  ControlInput in;
  in.velocity = {0.2, 0.3};
  const ControlOutput out = rpp.compute(in);
  ASSERT_EQ(out.status, ControlOutput::Status::Running);
  const double v = 0.26 * 0.3 / 0.9;
  EXPECT_NEAR(out.command.v, v, 1e-9);
  EXPECT_NEAR(out.command.omega, v * 10.0 / 3.0, 1e-9);
  EXPECT_NEAR(rpp.last_carrot().x(), 0.3 * c, 1e-9);
}

TEST(RegulatedPurePursuit, CostAndApproachRegulationMatchHandValues) {
  // Cost 100 under the robot: obstacle distance 0.21 - ln(100/252)/3, below cost_scaling_dist 0.6.
  Costmap cm(GridGeometry{100, 20, 0.05, {-0.5, -0.5}}, 100);
  RegulatedPurePursuit rpp;
  rpp.set_path({Vec2(0.0, 0.0), Vec2(3.0, 0.0)});
  ControlInput in;
  in.velocity = {0.26, 0.0};
  in.costmap = &cm;
  const double d = 0.21 - std::log(100.0 / 252.0) / 3.0;
  EXPECT_NEAR(rpp.compute(in).command.v, 0.26 * d / 0.6, 1e-9);

  // 0.4 m of path left: approach scaling 0.26 * 0.4 / 0.6.
  RegulatedPurePursuit approach;
  approach.set_path({Vec2(0.0, 0.0), Vec2(0.4, 0.0)});
  in.costmap = nullptr;
  EXPECT_NEAR(approach.compute(in).command.v, 0.26 * 0.4 / 0.6, 1e-9);
  in.pose.x = 0.2;  // within the 0.25 m goal tolerance
  const ControlOutput done = approach.compute(in);
  EXPECT_EQ(done.status, ControlOutput::Status::GoalReached);
  EXPECT_EQ(done.command.v, 0.0);
}

TEST(RegulatedPurePursuit, NoPathOrBadInputs) {
  RegulatedPurePursuit rpp;
  EXPECT_EQ(rpp.name(), "regulated_pure_pursuit");
  ControlInput in;
  EXPECT_EQ(rpp.compute(in).status, ControlOutput::Status::Blocked);
  rpp.set_path({Vec2(0, 0), Vec2(1, 0)});
  rpp.reset();
  EXPECT_EQ(rpp.compute(in).status, ControlOutput::Status::Blocked);
  in.dt = 0.0;
  EXPECT_THROW(rpp.compute(in), ParameterError);

  RppConfig cfg;
  cfg.min_lookahead_dist = 1.0;
  cfg.max_lookahead_dist = 0.5;
  try {
    RegulatedPurePursuit bad(cfg);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "RppConfig.max_lookahead_dist");
  }
  cfg = {};
  cfg.collision.robot_radius = -0.1;
  EXPECT_THROW(cfg.validate(), ParameterError);
}

}  // namespace
}  // namespace fhdrl
