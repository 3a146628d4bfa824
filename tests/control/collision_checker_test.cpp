#include <fhdrl/control/collision_checker.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/rng.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace fhdrl {
namespace {

// 2 m x 1 m of free space, resolution 0.05, with one lethal cell covering [1.0, 1.05] x [0.5, 0.55].
Costmap one_obstacle() {
  Costmap cm(GridGeometry{40, 20, 0.05, {0.0, 0.0}}, 0);
  cm.at({20, 10}) = Costmap::kLethal;
  return cm;
}

TEST(CollisionChecker, ClearanceToNearestLethalSquare) {
  const Costmap cm = one_obstacle();
  CollisionChecker checker;
  EXPECT_NEAR(checker.clearance(cm, Vec2(0.9, 0.525)), 0.1, 1e-12);
  EXPECT_NEAR(checker.clearance(cm, Vec2(0.9, 0.4)), std::hypot(0.1, 0.1), 1e-12);
  EXPECT_NEAR(checker.clearance(cm, Vec2(0.5, 0.525)), 0.21, 1e-12);  // capped at the radius
  EXPECT_TRUE(checker.in_collision(cm, Vec2(0.9, 0.525)));
  EXPECT_FALSE(checker.in_collision(cm, Vec2(0.75, 0.525)));  // 0.25 m away
}

TEST(CollisionChecker, CentreCellRulesAndUnknown) {
  Costmap cm(GridGeometry{10, 10, 0.05, {0.0, 0.0}}, 0);
  cm.at({2, 2}) = Costmap::kInscribed;
  cm.at({7, 7}) = Costmap::kNoInformation;
  CollisionChecker lenient;
  EXPECT_TRUE(lenient.in_collision(cm, Vec2(0.125, 0.125)));
  EXPECT_FALSE(lenient.in_collision(cm, Vec2(0.375, 0.375)));
  EXPECT_FALSE(lenient.in_collision(cm, Vec2(-1.0, 0.2)));
  CollisionCheckConfig cfg;
  cfg.unknown_is_obstacle = true;
  CollisionChecker strict(cfg);
  EXPECT_TRUE(strict.in_collision(cm, Vec2(0.375, 0.375)));
  EXPECT_TRUE(strict.in_collision(cm, Vec2(-1.0, 0.2)));
  cfg.robot_radius = 0.0;
  EXPECT_THROW(CollisionChecker bad(cfg), ParameterError);
}

TEST(CollisionChecker, TrajectoryStopsAtHorizon) {
  const Costmap cm = one_obstacle();
  CollisionChecker checker;
  const Pose2 start{0.3, 0.525, 0.0};
  // Contact when the centre is within 0.21 of x = 1.0, i.e. after 0.49 m of travel.
  EXPECT_FALSE(checker.trajectory_collides(cm, start, {0.25, 0.0}, 10.0, 0.47));
  EXPECT_TRUE(checker.trajectory_collides(cm, start, {0.25, 0.0}, 10.0, 0.51));
  EXPECT_FALSE(checker.trajectory_collides(cm, start, {0.25, 0.0}, 1.9, 10.0));  // 0.475 m
  EXPECT_TRUE(checker.trajectory_collides(cm, start, {0.25, 0.0}, 2.1, 10.0));
  EXPECT_FALSE(checker.trajectory_collides(cm, start, {-0.25, 0.0}, 10.0, 0.3));  // backwards is clear
  EXPECT_FALSE(checker.trajectory_collides(cm, Pose2{0.9, 0.525, 0.0}, {0.0, 1.0}, 1.0, 1.0));  // turning in place
}

TEST(CollisionChecker, StartInCollisionMayOnlyMoveAway) {
  const Costmap cm = one_obstacle();
  CollisionChecker checker;
  const Pose2 touching{0.9, 0.525, 0.0};
  ASSERT_TRUE(checker.in_collision(cm, touching.position()));
  EXPECT_TRUE(checker.trajectory_collides(cm, touching, {0.1, 0.0}, 1.0, 0.05));
  EXPECT_FALSE(checker.trajectory_collides(cm, touching, {-0.1, 0.0}, 1.0, 0.3));
}

// The box is 0.281 x 0.306 m; its corner lies 0.2077 m from the centre at 47.4 degrees off the heading.
TEST(CollisionChecker, FootprintClearanceOfTheBox) {
  const Costmap cm = one_obstacle();  // lethal [1.0, 1.05] x [0.5, 0.55]
  CollisionChecker checker;
  // Facing the cell: the front edge (0.1405 m ahead) is 0.01 m from it.
  EXPECT_NEAR(checker.footprint_clearance(cm, Pose2{1.0 - 0.1505, 0.525, 0.0}), 0.01, 1e-9);
  EXPECT_TRUE(checker.in_collision(cm, Pose2{1.0 - 0.1505, 0.525, 0.0}));
  // Sideways to it, 0.153 + 0.015 from the centre: inside the 2 cm margin, outside the box.
  EXPECT_NEAR(checker.footprint_clearance(cm, Pose2{1.0 - 0.168, 0.525, M_PI / 2}), 0.015, 1e-9);
  // Capped at the margin far away; 0 when overlapping.
  EXPECT_EQ(checker.footprint_clearance(cm, Pose2{0.3, 0.525, 0.3}), 0.02);
  EXPECT_EQ(checker.footprint_clearance(cm, Pose2{0.95, 0.525, 0.3}), 0.0);
  // The disc (0.21) is clear at 0.22, the box facing along x too; its corner turned at the cell is not.
  const Vec2 p(1.0 - 0.22, 0.525);
  EXPECT_FALSE(checker.in_collision(cm, p));
  EXPECT_FALSE(checker.in_collision(cm, Pose2{p.x(), p.y(), M_PI / 2}));
  const double corner = std::atan2(0.153, 0.1405);
  EXPECT_NEAR(checker.footprint_clearance(cm, Pose2{p.x(), p.y(), corner}), 0.22 - std::hypot(0.1405, 0.153), 1e-9);
  EXPECT_TRUE(checker.rotation_collides(cm, Pose2{p.x(), p.y(), M_PI / 2}, -M_PI / 2));
  EXPECT_TRUE(checker.trajectory_collides(cm, Pose2{p.x(), p.y(), M_PI / 2}, {0.0, -1.0}, 2.0, 1.0));
  EXPECT_FALSE(checker.rotation_collides(cm, Pose2{p.x(), p.y(), M_PI / 2}, 0.3));  // corner turns away
  // Corner to corner at an angle (stdr_hospital_section fh-td3 seed 1): the box's corner 2.45 cm
  // from the cell's, yet only 1.7 cm apart along the robot's axes, which is what Box2D tests.
  const Pose2 slanted{1.0 - 0.167, 0.5 + 0.161, 0.058};
  EXPECT_GT(checker.footprint_clearance(cm, slanted), 0.016);
  EXPECT_LT(checker.footprint_clearance(cm, slanted), 0.018);
  EXPECT_TRUE(checker.in_collision(cm, slanted));
  // Off: the disc alone.
  CollisionCheckConfig disc_only;
  disc_only.footprint_length = 0.0;
  EXPECT_FALSE(CollisionChecker(disc_only).rotation_collides(cm, Pose2{p.x(), p.y(), M_PI / 2}, -M_PI / 2));
  CollisionCheckConfig bad;
  bad.contact_margin = -0.01;
  EXPECT_THROW(CollisionChecker{bad}, ParameterError);
}

// The yaw, turning counter-clockwise from `start` in 0.005 rad steps, at which the box first comes
// within the contact margin of a lethal cell (rotation_collides, an independent check); 10 if none
// within 3 rad.
double first_contact_turn(const CollisionChecker& checker, const Costmap& cm, const Pose2& start) {
  for (double a = 0.005; a < 3.0; a += 0.005)
    if (checker.rotation_collides(cm, start, a)) return a;
  return 10.0;
}

TEST(CollisionChecker, StoppingCoversTheTurnTheRobotCoastsThrough) {
  // Turning at 1.5 rad/s with 3.2 rad/s^2 of braking, the robot coasts 1.5^2 / (2 * 3.2) = 0.35 rad
  // after any stop. A command of 0.05 rad/s, checked as that command alone for 0.6 s, turns 0.03 rad.
  const Costmap cm = one_obstacle();  // lethal [1.0, 1.05] x [0.5, 0.55]
  CollisionChecker checker;
  const double coast = 1.5 * 1.5 / (2.0 * 3.2);
  const Twist turning{0.0, 1.5}, slow_turn{0.0, 0.05};
  int near = 0, far = 0;
  for (double yaw = -M_PI; yaw < M_PI; yaw += 0.05) {
    const Pose2 start{0.8, 0.525, yaw};  // the cell 0.2 m ahead of the centre, 0.06 m off the front
    if (checker.footprint_clearance(cm, start) < checker.config().contact_margin) continue;
    const double contact = first_contact_turn(checker, cm, start);
    // The command's own check sees nothing within its 0.03 rad at any of these starts.
    if (contact > 0.05) {
      EXPECT_FALSE(checker.trajectory_collides(cm, start, slow_turn, 0.6, 0.25)) << yaw;
    }
    if (contact < coast - 0.03) {
      ++near;
      EXPECT_TRUE(checker.stopping_collides(cm, start, turning, slow_turn, 0.05, 0.01, 2.5, 3.2)) << yaw;
      // From rest the same command turns about 0.0004 rad before it stops.
      if (contact > 0.01) {
        EXPECT_FALSE(checker.stopping_collides(cm, start, Twist{}, slow_turn, 0.05, 0.01, 2.5, 3.2)) << yaw;
      }
    } else if (contact > coast + 0.05 + 0.03) {  // also the 0.05 s of the command before braking
      ++far;
      EXPECT_FALSE(checker.stopping_collides(cm, start, turning, slow_turn, 0.05, 0.01, 2.5, 3.2)) << yaw;
    }
  }
  EXPECT_GT(near, 3);
  EXPECT_GT(far, 3);
}

TEST(CollisionChecker, StoppingCoversTheDistanceTheRobotCoasts) {
  // Driving at 0.26 m/s towards the cell, with 2.5 m/s^2 of braking: 0.05 s of the command and then
  // 0.26^2 / (2 * 2.5) = 0.0135 m of braking, about 0.027 m in all.
  const Costmap cm = one_obstacle();
  CollisionChecker checker;
  const double front = 0.5 * checker.config().footprint_length, margin = checker.config().contact_margin;
  const Twist driving{0.26, 0.0};
  const Twist creep{0.01, 0.0};
  // Front face 0.02 + 0.01 m short of the cell: the creep alone stays clear, its coast does not.
  const Pose2 close{1.0 - margin - 0.01 - front, 0.525, 0.0};
  // (the box itself; trajectory_collides also tests the 0.21 m disc, which is already too close)
  EXPECT_GE(checker.footprint_clearance(cm, Pose2{close.x + 0.006, close.y, 0.0}), margin);
  EXPECT_TRUE(checker.stopping_collides(cm, close, driving, creep, 0.05, 0.01, 2.5, 3.2));
  EXPECT_FALSE(checker.stopping_collides(cm, close, Twist{}, creep, 0.05, 0.01, 2.5, 3.2));
  // 0.02 + 0.04 m short: 0.027 m of coast fits.
  const Pose2 clear{1.0 - margin - 0.04 - front, 0.525, 0.0};
  EXPECT_FALSE(checker.stopping_collides(cm, clear, driving, creep, 0.05, 0.01, 2.5, 3.2));
  // Already within the margin: backing away passes, coasting on does not.
  const Pose2 touching{1.0 - 0.5 * margin - front, 0.525, 0.0};
  EXPECT_FALSE(checker.stopping_collides(cm, touching, Twist{-0.1, 0.0}, Twist{-0.1, 0.0}, 0.05, 0.01, 2.5, 3.2));
  EXPECT_TRUE(checker.stopping_collides(cm, touching, Twist{0.05, 0.0}, Twist{}, 0.05, 0.01, 2.5, 3.2));
}

TEST(CollisionChecker, StoppingTestsEveryPhysicsStepItCouldTouchAt) {
  // Against the plain version: the same ramp (each 0.01 s step moves v and omega at most accel x
  // 0.01 towards the goal: the command for 0.05 s, then 0) with the box tested after every step.
  // Grazes a fraction of a millimetre deep between two 0.05 rad samples must not slip through.
  Costmap cm(GridGeometry{40, 40, 0.05, {-1.0, -1.0}}, 0);
  Rng rng(7);
  for (int i = 0; i < 12; ++i) cm.at({10 + static_cast<int>(rng.uniform_int(20)), 10 + static_cast<int>(rng.uniform_int(20))}) = Costmap::kLethal;
  CollisionChecker checker;
  const double margin = checker.config().contact_margin;
  const auto plain = [&](Pose2 pose, Twist now, const Twist& command) {
    const double start = checker.footprint_clearance(cm, pose);
    const double floor = start < margin ? start - 1e-9 : margin;
    for (int k = 0; k < 1000; ++k) {
      const Twist goal = k < 5 ? command : Twist{};
      now.v += std::clamp(goal.v - now.v, -0.025, 0.025);
      now.omega += std::clamp(goal.omega - now.omega, -0.032, 0.032);
      const double mid = pose.yaw + 0.5 * now.omega * 0.01;
      pose.x += now.v * 0.01 * std::cos(mid);
      pose.y += now.v * 0.01 * std::sin(mid);
      pose.yaw += now.omega * 0.01;
      if (checker.footprint_clearance(cm, pose) < floor) return true;
      if (k >= 5 && now.v == 0.0 && now.omega == 0.0) return false;
    }
    return false;
  };
  int collide = 0, trials = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose2 start{rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-M_PI, M_PI)};
    const Twist velocity{rng.uniform(-0.26, 0.26), rng.uniform(-1.8, 1.8)};
    const Twist command{rng.uniform(-0.26, 0.26), rng.uniform(-1.8, 1.8)};
    const bool expected = plain(start, velocity, command);
    ASSERT_EQ(checker.stopping_collides(cm, start, velocity, command, 0.05, 0.01, 2.5, 3.2), expected)
        << i << " at " << start.x << ", " << start.y << ", " << start.yaw;
    collide += expected;
    ++trials;
  }
  EXPECT_GT(collide, trials / 10);
  EXPECT_LT(collide, trials * 9 / 10);
}

TEST(ScanBlocksMotion, CorridorAheadOrBehind) {
  LaserScan scan;
  scan.angle_min = 0.0;
  scan.angle_increment = M_PI / 2;  // beams at 0, 90, 180, 270 degrees
  scan.ranges = {LaserScan::kNoHit, 0.25f, LaserScan::kNoHit, LaserScan::kNoHit};
  EXPECT_FALSE(scan_blocks_motion(scan, 1.0, 0.21, 0.1));  // 0.25 m to the left is outside the swept corridor
  scan.ranges = {0.3f, LaserScan::kNoHit, LaserScan::kNoHit, LaserScan::kNoHit};
  EXPECT_TRUE(scan_blocks_motion(scan, 1.0, 0.21, 0.1));
  EXPECT_FALSE(scan_blocks_motion(scan, 1.0, 0.21, 0.05));
  EXPECT_FALSE(scan_blocks_motion(scan, -1.0, 0.21, 0.1));
  scan.ranges = {LaserScan::kNoHit, LaserScan::kNoHit, 0.3f, LaserScan::kNoHit};
  EXPECT_TRUE(scan_blocks_motion(scan, -1.0, 0.21, 0.1));
  scan.ranges = {0.05f, LaserScan::kNoHit, LaserScan::kNoHit, LaserScan::kNoHit};  // below range_min: invalid
  EXPECT_FALSE(scan_blocks_motion(scan, 1.0, 0.21, 0.1));
}

}  // namespace
}  // namespace fhdrl
