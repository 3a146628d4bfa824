#include "sim/sim_test_util.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/sim/simulation.hpp>
#include <fhdrl/sim/start_pose.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace fhdrl {
namespace {

TEST(Simulation, SpeedAndAccelerationLimits) {
  const OccupancyGrid grid = test::room(200, 200);  // 10 m: room to accelerate
  Simulation sim(grid, SimConfig{}, {5.0, 5.0, 0.0}, 1);
  const double dv = 2.5 * 0.01, dw = 3.2 * 0.01;  // per 100 Hz step
  for (int k = 1; k <= 30; ++k) {
    sim.step({1.0, 5.0});
    EXPECT_NEAR(sim.limited_command().v, std::min(0.26, k * dv), 1e-12) << k;
    EXPECT_NEAR(sim.limited_command().omega, std::min(1.82, k * dw), 1e-12) << k;
  }
  for (int k = 0; k < 100; ++k) sim.step({1.0, 5.0});
  EXPECT_DOUBLE_EQ(sim.limited_command().v, 0.26);
  EXPECT_DOUBLE_EQ(sim.limited_command().omega, 1.82);
  // Achieved velocity follows the limited command in free space (float physics: 1e-3).
  EXPECT_NEAR(sim.velocity().v, 0.26, 1e-3);
  EXPECT_NEAR(sim.velocity().omega, 1.82, 1e-3);
  // Reversal ramps down through zero at the same rate.
  sim.step({-1.0, -5.0});
  EXPECT_NEAR(sim.limited_command().v, 0.26 - dv, 1e-12);
  EXPECT_NEAR(sim.limited_command().omega, 1.82 - dw, 1e-12);
}

TEST(Simulation, StraightDriveMatchesKinematics) {
  const OccupancyGrid grid = test::room(200, 200);
  const Pose2 start{2.0, 3.0, 0.5};
  Simulation sim(grid, SimConfig{}, start, 1);
  for (int k = 0; k < 200; ++k) sim.step({0.2, 0.0});
  // 0.2 m/s reached after 8 steps of 0.025 m/s^2*dt ramp: distance = 0.2*2 - ramp loss.
  double expected = 0.0, v = 0.0;
  for (int k = 0; k < 200; ++k) {
    v = std::min(0.2, v + 0.025);
    expected += v * 0.01;
  }
  EXPECT_NEAR(sim.distance_travelled(), expected, 1e-3);
  EXPECT_NEAR(sim.pose().x, start.x + expected * std::cos(0.5), 1e-3);
  EXPECT_NEAR(sim.pose().y, start.y + expected * std::sin(0.5), 1e-3);
  EXPECT_NEAR(sim.pose().yaw, 0.5, 1e-4);
  EXPECT_EQ(sim.collisions(), 0);
  EXPECT_FALSE(sim.in_contact());
  // Odometry noise is off by default: odometry is the ground truth.
  EXPECT_EQ(sim.odometry().x, sim.pose().x);
  EXPECT_EQ(sim.odometry().yaw, sim.pose().yaw);
}

// What CollisionCheckConfig::contact_margin (0.02 m) stands for: Box2D counts a contact once the
// robot's box and a wall's box are within their two polygon skins (b2_polygonRadius, 1 cm each).
TEST(Simulation, ContactCountsWithinTheTwoCentimetrePolygonSkins) {
  const OccupancyGrid grid = test::room(40, 40);  // wall face at x = 1.95
  const double half = 0.5 * SimConfig{}.robot.length;
  Simulation sim(grid, SimConfig{}, {1.7, 1.0, 0.0}, 1);
  double gap = 1.0;
  for (int k = 0; k < 2000 && sim.static_collisions() == 0; ++k) {  // creeping at 0.5 mm per step
    gap = 1.95 - (sim.pose().x + half);
    sim.step({0.05, 0.0});
  }
  EXPECT_EQ(sim.static_collisions(), 1);
  EXPECT_GT(gap, 0.018);  // the box's core never came nearer than the skins
  EXPECT_LE(gap, 0.0205);
}

TEST(Simulation, DriveIntoAWallStopsAtItAndCountsOneCollision) {
  // Wall face at x = 1.95 (room 40 x 40 cells of 0.05 m).
  const OccupancyGrid grid = test::room(40, 40);
  for (bool disc : {false, true}) {
    SimConfig cfg;
    cfg.robot.disc_footprint = disc;
    Simulation sim(grid, cfg, {1.0, 1.0, 0.0}, 1);
    for (int k = 0; k < 800; ++k) sim.step({0.26, 0.0});  // 8 s: reaches the wall after ~3 s
    const double front = disc ? cfg.robot.circumscribed_radius() : 0.5 * cfg.robot.length;
    EXPECT_LE(sim.pose().x + front, 1.95 + 1e-3) << "disc " << disc;
    EXPECT_GE(sim.pose().x + front, 1.95 - 0.03) << "disc " << disc;
    EXPECT_NEAR(sim.pose().y, 1.0, 1e-3);
    EXPECT_NEAR(sim.pose().yaw, 0.0, 1e-3);
    EXPECT_EQ(sim.collisions(), 1) << "disc " << disc;
    EXPECT_EQ(sim.static_collisions(), 1);
    EXPECT_EQ(sim.dynamic_collisions(), 0);
    EXPECT_TRUE(sim.in_contact());
    EXPECT_NEAR(sim.velocity().v, 0.0, 1e-2);
    // Backing off ends the episode; driving in again is a second one.
    for (int k = 0; k < 200; ++k) sim.step({-0.26, 0.0});
    EXPECT_FALSE(sim.in_contact());
    for (int k = 0; k < 400; ++k) sim.step({0.26, 0.0});
    EXPECT_EQ(sim.collisions(), 2);
  }
}

TEST(Simulation, PushingAStandingObstacleIsOneDynamicCollision) {
  const OccupancyGrid grid = test::room(80, 80);
  SimConfig cfg;
  cfg.obstacles.count = 1;
  cfg.obstacles.speed = 0.0;
  const Vec2 start(2.0, 2.0);
  // Same seed and start position: the same placement, now with the robot facing it.
  const Pose2 ob = Simulation(grid, cfg, {start.x(), start.y(), 0.0}, 4).dynamic_obstacle_poses().at(0);
  const Vec2 rel = ob.position() - start;
  const double yaw = std::atan2(rel.y(), rel.x());
  Simulation sim(grid, cfg, {start.x(), start.y(), yaw}, 4);
  ASSERT_EQ(sim.dynamic_obstacle_poses().at(0).x, ob.x);
  const int steps = static_cast<int>((rel.norm() / 0.26 + 4.0) * 100.0);
  for (int k = 0; k < steps; ++k) sim.step({0.26, 0.0});
  EXPECT_EQ(sim.dynamic_collisions(), 1);
  EXPECT_EQ(sim.static_collisions(), 0);
  EXPECT_TRUE(sim.in_contact());
  // Stopped in front of it: centre distance about robot half length + obstacle radius.
  const double gap = (sim.pose().position() - ob.position()).norm();
  EXPECT_GT(gap, 0.5 * 0.281 + 0.15 - 1e-3);
  EXPECT_LT(gap, 0.5 * 0.281 + 0.15 + 0.03);
  EXPECT_NEAR(sim.dynamic_obstacle_poses().at(0).x, ob.x, 1e-6);  // kinematic: not pushed
}

TEST(Simulation, ObstaclesStayInFreeSpaceAndKeepTheirSpeed) {
  OccupancyGrid grid = test::room(80, 80);
  for (int y = 20; y < 60; ++y) grid.at({40, y}) = OccupancyGrid::kOccupied;  // an inner wall
  for (auto motion : {DynamicObstaclesConfig::Motion::Bounce, DynamicObstaclesConfig::Motion::Patrol}) {
    SimConfig cfg;
    cfg.obstacles.count = 5;
    cfg.obstacles.motion = motion;
    cfg.obstacles.speed = 0.3;
    Simulation sim(grid, cfg, {1.0, 1.0, 0.0}, 9);
    auto before = sim.dynamic_obstacle_poses();
    for (const Pose2& p : before) EXPECT_GE((p.position() - Vec2(1.0, 1.0)).norm(), 1.0);
    double travelled = 0.0;
    for (int k = 0; k < 1000; ++k) {
      sim.step({});
      const auto now = sim.dynamic_obstacle_poses();
      for (std::size_t i = 0; i < now.size(); ++i) {
        const Vec2 step = now[i].position() - before[i].position();
        EXPECT_LE(step.norm(), 0.3 * 0.01 + 1e-5);
        travelled += step.norm();
        // The disc never overlaps a wall cell: its centre keeps its radius from every face.
        const Vec2 p = now[i].position();
        EXPECT_TRUE(pose_is_free(grid, now[i], RobotDescription{0.0, 0.0}, 0.15)) << p.x() << "," << p.y();
      }
      before = now;
    }
    EXPECT_GT(travelled, 0.5 * 5 * 0.3 * 10.0);  // mostly moving, not stuck
  }
}

TEST(Simulation, OdometryDriftsOnlyWhenEnabled) {
  const OccupancyGrid grid = test::room(100, 100);
  SimConfig cfg;
  cfg.odometry.enabled = true;
  Simulation sim(grid, cfg, {2.5, 2.5, 0.0}, 3);
  for (int k = 0; k < 1000; ++k) sim.step({0.2, 0.3});
  const Vec2 err = sim.odometry().position() - sim.pose().position();
  EXPECT_GT(err.norm(), 1e-6);
  EXPECT_LT(err.norm(), 0.3);  // ~2 m travelled with 0.02 m/sqrt(m): centimetres
  EXPECT_LT(std::abs(wrap_angle(sim.odometry().yaw - sim.pose().yaw)), 0.3);
}

std::uint64_t run_hash(std::uint64_t seed, DynamicObstaclesConfig::Motion motion, bool broadphase) {
  OccupancyGrid grid = test::room(80, 60);
  for (int x = 30; x < 50; ++x) grid.at({x, 30}) = OccupancyGrid::kOccupied;
  grid.at({10, 50}) = OccupancyGrid::kUnknown;
  SimConfig cfg;
  cfg.obstacles.count = 4;
  cfg.obstacles.motion = motion;
  cfg.lidar.noise_stddev = 0.01;
  cfg.lidar.dropout = 0.05;
  cfg.lidar.use_broadphase = broadphase;
  cfg.odometry.enabled = true;
  Simulation sim(grid, cfg, {0.8, 0.8, 0.4}, seed);
  test::Hasher h;
  for (int k = 0; k < 500; ++k) {
    sim.step({0.26, k < 250 ? 0.6 : -0.4});
    const Pose2 p = sim.pose(), o = sim.odometry();
    h.add(p.x), h.add(p.y), h.add(p.yaw), h.add(o.x), h.add(o.y), h.add(o.yaw);
    for (const Pose2& q : sim.dynamic_obstacle_poses()) h.add(q.x), h.add(q.y);
    if (sim.scan_ready())
      for (float r : sim.last_scan().ranges) h.add(r);
  }
  h.add(sim.collisions());
  return h.h;
}

TEST(Simulation, SameSeedIsBitIdenticalOtherSeedDiffers) {
  for (auto motion : {DynamicObstaclesConfig::Motion::Bounce, DynamicObstaclesConfig::Motion::Patrol}) {
    for (bool broadphase : {false, true}) {
      const std::uint64_t a = run_hash(21, motion, broadphase);
      EXPECT_EQ(a, run_hash(21, motion, broadphase));
      EXPECT_NE(a, run_hash(22, motion, broadphase));
    }
  }
}

TEST(Simulation, UnplaceableObstaclesThrow) {
  const OccupancyGrid grid = test::room(20, 20);  // 0.9 m inside: no spot 1 m from the start
  SimConfig cfg;
  cfg.obstacles.count = 1;
  EXPECT_THROW(Simulation(grid, cfg, {0.5, 0.5, 0.0}, 1), Error);
}

TEST(Simulation, MovedFromKeepsWorking) {
  const OccupancyGrid grid = test::room(40, 40);
  Simulation a(grid, SimConfig{}, {1.0, 1.0, 0.0}, 1);
  Simulation b = std::move(a);
  b.step({0.1, 0.0});
  EXPECT_GT(b.distance_travelled(), 0.0);
}

}  // namespace
}  // namespace fhdrl
