#include "sim/sim_test_util.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/core/grid_line.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/sim/simulation.hpp>
#include <fhdrl/sim/start_pose.hpp>
#include <fhdrl/sim/static_geometry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace fhdrl {
namespace {

// Range from (px, py) along angle a to the inside faces of the box [lo, hi], metres.
double box_range(double px, double py, double a, Vec2 lo, Vec2 hi) {
  const double c = std::cos(a), s = std::sin(a);
  double t = std::numeric_limits<double>::infinity();
  if (c > 1e-12) t = std::min(t, (hi.x() - px) / c);
  if (c < -1e-12) t = std::min(t, (lo.x() - px) / c);
  if (s > 1e-12) t = std::min(t, (hi.y() - py) / s);
  if (s < -1e-12) t = std::min(t, (lo.y() - py) / s);
  return t;
}

class LidarPaths : public ::testing::TestWithParam<bool> {};

TEST_P(LidarPaths, RangesMatchTheRoomGeometry) {
  // 2.0 x 1.5 m grid with one-cell walls: the wall faces are at 0.05 and 1.95 (x), 0.05 and 1.45 (y).
  const OccupancyGrid grid = test::room(40, 30);
  SimConfig cfg;
  cfg.lidar.use_broadphase = GetParam();
  const Pose2 start{0.83, 0.61, 0.3};
  Simulation sim(grid, cfg, start, 1);
  const LaserScan& scan = sim.cast_scan();
  ASSERT_EQ(scan.size(), 360u);
  EXPECT_EQ(scan.angle_min, 0.0);
  EXPECT_NEAR(scan.angle_increment, 2.0 * M_PI / 360.0, 1e-15);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double expected = box_range(start.x, start.y, start.yaw + scan.angle(i), {0.05, 0.05}, {1.95, 1.45});
    ASSERT_TRUE(LaserScan::is_hit(scan.ranges[i])) << "beam " << i;
    EXPECT_NEAR(scan.ranges[i], expected, 1e-3) << "beam " << i;
  }
  // The periodic scan at t = 0 is the same scan (no noise configured).
  EXPECT_TRUE(sim.scan_ready());
  EXPECT_EQ(sim.last_scan().ranges, scan.ranges);
}

TEST_P(LidarPaths, BeyondRangeMaxAndBelowRangeMinReadInfinity) {
  // A 10 m room: from its centre every wall is 4.95 m away, beyond the 3.5 m range.
  const OccupancyGrid big = test::room(200, 200);
  SimConfig cfg;
  cfg.lidar.use_broadphase = GetParam();
  Simulation far(big, cfg, {5.0, 5.0, 0.0}, 1);
  for (float r : far.cast_scan().ranges) EXPECT_EQ(r, LaserScan::kNoHit);

  // 0.3 m from the left wall with range_min 0.5: beams that would read < 0.5 read +inf instead.
  const OccupancyGrid grid = test::room(40, 30);
  cfg.lidar.range_min = 0.5;
  const Pose2 start{0.35, 0.75, 0.0};
  Simulation near(grid, cfg, start, 1);
  const LaserScan& scan = near.cast_scan();
  int short_beams = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double expected = box_range(start.x, start.y, scan.angle(i), {0.05, 0.05}, {1.95, 1.45});
    if (expected < 0.5 - 1e-3) {
      ++short_beams;
      EXPECT_EQ(scan.ranges[i], LaserScan::kNoHit) << "beam " << i;
    } else if (expected > 0.5 + 1e-3) {
      EXPECT_NEAR(scan.ranges[i], expected, 1e-3) << "beam " << i;
    }
  }
  EXPECT_GT(short_beams, 40);  // the left wall within 0.5 m spans about +-53 degrees
}

TEST_P(LidarPaths, BeamsNeverHitTheRobotItself) {
  const OccupancyGrid grid = test::room(100, 100);
  for (bool disc : {false, true}) {
    SimConfig cfg;
    cfg.lidar.use_broadphase = GetParam();
    cfg.lidar.range_min = 0.0;
    cfg.lidar.mount_x = -0.064;  // the waffle_pi's LDS sits behind the centre, inside the body
    cfg.robot.disc_footprint = disc;
    Simulation sim(grid, cfg, {2.5, 2.5, 0.7}, 1);
    for (float r : sim.cast_scan().ranges) EXPECT_GT(r, 2.0f);  // nearest wall face is 2.45 m off
  }
}

TEST_P(LidarPaths, DynamicObstacleShortensTheBeamsTowardIt) {
  const OccupancyGrid grid = test::room(80, 80);  // 4 x 4 m
  for (auto shape : {DynamicObstaclesConfig::Shape::Cylinder, DynamicObstaclesConfig::Shape::Box}) {
    SimConfig cfg;
    cfg.lidar.use_broadphase = GetParam();
    cfg.obstacles.count = 1;
    cfg.obstacles.speed = 0.0;
    cfg.obstacles.shape = shape;
    const Pose2 start{2.0, 2.0, 0.0};
    Simulation sim(grid, cfg, start, 11);
    const Pose2 ob = sim.dynamic_obstacle_poses().at(0);
    const Vec2 rel = ob.position() - start.position();
    const double d = rel.norm();
    ASSERT_GE(d, 1.0);
    const double bearing = std::atan2(rel.y(), rel.x());
    const int beam = static_cast<int>(std::lround(bearing / (2.0 * M_PI / 360.0)) + 360) % 360;
    const LaserScan& scan = sim.cast_scan();
    const double wall = box_range(start.x, start.y, scan.angle(beam), {0.05, 0.05}, {3.95, 3.95});
    // The beam within half a degree of the centre meets the near face: d - r for the cylinder,
    // between d - s/2 and d - s/2*sqrt(2) for the axis-aligned box.
    const double half = 0.5 * cfg.obstacles.size;
    const double lo = shape == DynamicObstaclesConfig::Shape::Box ? d - half * std::sqrt(2.0) : d - half - 1e-3;
    EXPECT_LT(scan.ranges[beam], wall - 0.1);
    EXPECT_GE(scan.ranges[beam], lo - 1e-2);
    EXPECT_LE(scan.ranges[beam], d - half + 1e-2);
    // The opposite beam still sees the wall.
    const int back = (beam + 180) % 360;
    EXPECT_NEAR(scan.ranges[back], box_range(start.x, start.y, scan.angle(back), {0.05, 0.05}, {3.95, 3.95}),
                1e-3);
  }
}

INSTANTIATE_TEST_SUITE_P(Sim, LidarPaths, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Broadphase" : "GridWalk"; });

TEST(Lidar, BothPathsAgreeWithMovingObstacles) {
  const OccupancyGrid grid = test::room(80, 80);
  SimConfig a, b;
  a.obstacles.count = b.obstacles.count = 4;
  b.lidar.use_broadphase = true;
  Simulation sa(grid, a, {2.0, 2.0, 0.0}, 5), sb(grid, b, {2.0, 2.0, 0.0}, 5);
  for (int k = 0; k < 200; ++k) {
    sa.step({0.0, 0.5});
    sb.step({0.0, 0.5});
  }
  const LaserScan& ra = sa.cast_scan();
  const LaserScan& rb = sb.cast_scan();
  for (std::size_t i = 0; i < ra.size(); ++i) {
    if (LaserScan::is_hit(ra.ranges[i]) || LaserScan::is_hit(rb.ranges[i])) {
      EXPECT_NEAR(ra.ranges[i], rb.ranges[i], 1e-3) << i;
    }
  }
}

// The lidar's static range as the grid walk computed it before it skipped through clear cells:
// one GridRay::advance() at a time, a range test before and a cell test after every step.
double step_by_step_range(const OccupancyGrid& grid, bool unknown_solid, const Vec2& origin, const Vec2& dir,
                          double max_range) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const GridGeometry& g = grid.geometry;
  const double res = g.resolution;
  const double px = (origin.x() - g.origin.x()) / res, py = (origin.y() - g.origin.y()) / res;
  const double fx = std::floor(px), fy = std::floor(py);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < g.width && fy < g.height)) return inf;
  auto kind = [&](Cell c) {  // 0 clear, 1 solid, 2 exit
    if (!g.contains(c)) return unknown_solid ? 1 : 2;
    return is_solid_cell(grid, c, unknown_solid) ? 1 : 0;
  };
  GridRay ray = GridRay::in_cells(px, py, dir.x(), dir.y());
  if (kind(ray.cell) == 1) return 0.0;
  const double t_max = max_range / res;
  while (true) {
    const double t = ray.exit_t();
    if (t > t_max) return inf;
    ray.advance();
    const int k = kind(ray.cell);
    if (k != 0) return k == 1 ? t * res : inf;
  }
}

// The scan the step-by-step walk gives from the simulation's pose (no obstacles, no noise).
std::vector<float> step_by_step_scan(const OccupancyGrid& grid, const SimConfig& cfg, const Pose2& pose) {
  const LidarConfig& lc = cfg.lidar;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const Vec2 origin = pose.position() + lc.mount_x * Vec2(c, s);
  std::vector<float> out(static_cast<std::size_t>(lc.beams));
  for (int i = 0; i < lc.beams; ++i) {
    const double a = 2.0 * M_PI * i / lc.beams;
    const double bc = std::cos(a), bs = std::sin(a);
    const Vec2 dir(c * bc - s * bs, s * bc + c * bs);
    const double range = step_by_step_range(grid, cfg.treat_unknown_as_solid, origin, dir, lc.range_max);
    const bool valid = range >= lc.range_min && range <= lc.range_max;
    out[static_cast<std::size_t>(i)] = valid ? static_cast<float>(range) : LaserScan::kNoHit;
  }
  return out;
}

// Random rooms with boxes, single solid and unknown cells, open or closed outside, several
// resolutions and ranges (long enough that the clearance cap matters, and one without a limit): every beam of
// every scan equals the step-by-step walk's, bit for bit.
TEST(Lidar, GridWalkEqualsTheStepByStepWalkBitForBit) {
  Rng rng(2024);
  std::size_t beams = 0, hits = 0;
  for (int world = 0; world < 24; ++world) {
    const int w = 60 + static_cast<int>(rng.uniform_int(340)), h = 60 + static_cast<int>(rng.uniform_int(340));
    const double res = world % 3 == 0 ? 0.05 : (world % 3 == 1 ? 0.032 : 0.1);
    OccupancyGrid grid(GridGeometry{w, h, res, {rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)}},
                       OccupancyGrid::kFree);
    const bool closed = world % 4 != 3;
    if (closed)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          if (x == 0 || y == 0 || x == w - 1 || y == h - 1) grid.at({x, y}) = OccupancyGrid::kOccupied;
    const int boxes = static_cast<int>(rng.uniform_int(12));
    for (int b = 0; b < boxes; ++b) {
      const int x0 = static_cast<int>(rng.uniform_int(w)), y0 = static_cast<int>(rng.uniform_int(h));
      const int bw = 1 + static_cast<int>(rng.uniform_int(30)), bh = 1 + static_cast<int>(rng.uniform_int(30));
      for (int y = y0; y < std::min(h, y0 + bh); ++y)
        for (int x = x0; x < std::min(w, x0 + bw); ++x) grid.at({x, y}) = OccupancyGrid::kOccupied;
    }
    for (int k = 0; k < w * h / 200; ++k)
      grid.at({static_cast<int>(rng.uniform_int(w)), static_cast<int>(rng.uniform_int(h))}) =
          k % 2 ? OccupancyGrid::kOccupied : OccupancyGrid::kUnknown;
    SimConfig cfg;
    cfg.treat_unknown_as_solid = closed;
    cfg.lidar.range_max = world % 2 ? 3.5 : (world % 8 == 4 ? 1e300 : 40.0);
    cfg.lidar.range_min = world % 5 == 0 ? 0.0 : 0.12;
    cfg.lidar.mount_x = world % 3 == 2 ? -0.064 : 0.0;
    for (int pose = 0; pose < 6; ++pose) {
      Pose2 start;
      try {
        start = random_start_pose(grid, cfg.robot, rng, 0.1, closed);
      } catch (const Error&) {
        break;
      }
      start.yaw = rng.uniform(-M_PI, M_PI);
      Simulation sim(grid, cfg, start, 1);
      for (int k = 0; k < 3; ++k) {
        const std::vector<float> expected = step_by_step_scan(grid, cfg, sim.pose());
        const LaserScan& scan = sim.cast_scan();
        ASSERT_EQ(scan.ranges.size(), expected.size());
        for (std::size_t i = 0; i < expected.size(); ++i) {
          ASSERT_EQ(std::memcmp(&scan.ranges[i], &expected[i], sizeof(float)), 0)
              << "world " << world << " pose " << pose << " beam " << i << ": " << scan.ranges[i] << " vs "
              << expected[i];
          hits += LaserScan::is_hit(expected[i]);
        }
        beams += expected.size();
        for (int j = 0; j < 7; ++j) sim.step({0.2, 0.9});
      }
    }
  }
  EXPECT_GT(beams, 100000u);
  EXPECT_GT(hits, beams / 4);
}

TEST(Lidar, PeriodicScansAtTheLidarRate) {
  const OccupancyGrid grid = test::room(40, 40);
  Simulation sim(grid, SimConfig{}, {1.0, 1.0, 0.0}, 1);
  EXPECT_TRUE(sim.scan_ready());
  int scans = 0;
  for (int k = 1; k <= 100; ++k) {
    sim.step({});
    EXPECT_EQ(sim.scan_ready(), k % 20 == 0) << "step " << k;  // 100 Hz physics, 5 Hz lidar
    scans += sim.scan_ready();
  }
  EXPECT_EQ(scans, 5);
  EXPECT_NEAR(sim.time(), 1.0, 1e-12);
}

TEST(Lidar, NoiseAndDropout) {
  const OccupancyGrid grid = test::room(40, 30);
  SimConfig cfg;
  cfg.lidar.noise_stddev = 0.01;
  cfg.lidar.dropout = 0.25;
  const Pose2 start{0.83, 0.61, 0.3};
  Simulation sim(grid, cfg, start, 1);
  int dropped = 0;
  double sum_sq = 0.0;
  int hits = 0;
  for (int rep = 0; rep < 10; ++rep) {
    const LaserScan& scan = sim.cast_scan();
    for (std::size_t i = 0; i < scan.size(); ++i) {
      // A dropout reads NaN (no reading), never +inf: every beam in the closed room has a wall to hit.
      if (std::isnan(scan.ranges[i])) {
        ++dropped;
        continue;
      }
      ASSERT_TRUE(LaserScan::is_hit(scan.ranges[i])) << "beam " << i;
      const double e = scan.ranges[i] - box_range(start.x, start.y, start.yaw + scan.angle(i), {0.05, 0.05}, {1.95, 1.45});
      sum_sq += e * e;
      ++hits;
    }
  }
  EXPECT_NEAR(dropped / 3600.0, 0.25, 0.03);
  EXPECT_NEAR(std::sqrt(sum_sq / hits), 0.01, 0.001);
}

}  // namespace
}  // namespace fhdrl
