#include <fhdrl/control/collision_checker.hpp>
#include <fhdrl/core/error.hpp>

#include <gtest/gtest.h>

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
