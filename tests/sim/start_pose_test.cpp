#include "sim/sim_test_util.hpp"

#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/sim/simulation.hpp>
#include <fhdrl/sim/start_pose.hpp>
#include <fhdrl/sim/static_geometry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace fhdrl {
namespace {

TEST(RobotDescription, CircumscribedRadiusOfTheWafflePi) {
  EXPECT_NEAR(RobotDescription{}.circumscribed_radius(), 0.5 * std::sqrt(0.281 * 0.281 + 0.306 * 0.306), 1e-12);
}

TEST(SimConfig, ValidateNamesTheField) {
  SimConfig c;
  c.lidar.beams = 0;
  try {
    c.validate();
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "lidar.beams");
    EXPECT_NE(std::string(e.what()).find("got 0"), std::string::npos) << e.what();
  }
  c = SimConfig{};
  c.robot.max_v = -1.0;
  EXPECT_THROW(c.validate(), ParameterError);
  c = SimConfig{};
  c.lidar.dropout = 1.5;
  EXPECT_THROW(c.validate(), ParameterError);
  c = SimConfig{};
  c.physics_hz = 0.0;
  EXPECT_THROW(c.validate(), ParameterError);
  EXPECT_NO_THROW(SimConfig{}.validate());
}

TEST(PoseIsFree, DiscAgainstWallsUnknownAndOutside) {
  const OccupancyGrid grid = test::room(40, 40);  // inner free square [0.05, 1.95]^2
  const RobotDescription robot;
  const double r = robot.circumscribed_radius();
  EXPECT_TRUE(pose_is_free(grid, {1.0, 1.0, 0.0}, robot, 0.0));
  // The disc edge just short of, then just past, the wall face at x = 0.05.
  EXPECT_TRUE(pose_is_free(grid, {0.05 + r + 0.001, 1.0, 0.0}, robot, 0.0));
  EXPECT_FALSE(pose_is_free(grid, {0.05 + r - 0.001, 1.0, 0.0}, robot, 0.0));
  EXPECT_FALSE(pose_is_free(grid, {0.05 + r + 0.001, 1.0, 0.0}, robot, 0.01));
  EXPECT_FALSE(pose_is_free(grid, {0.02, 1.0, 0.0}, robot, 0.0));

  OccupancyGrid open(GridGeometry{40, 40, 0.05, {0.0, 0.0}}, OccupancyGrid::kFree);
  open.at({20, 23}) = OccupancyGrid::kUnknown;
  EXPECT_FALSE(pose_is_free(open, {1.0, 1.0, 0.0}, robot, 0.0));
  EXPECT_TRUE(pose_is_free(open, {1.0, 1.0, 0.0}, robot, 0.0, /*unknown_as_solid=*/false));
  // Near the image edge: the outside is solid only with unknown_as_solid.
  EXPECT_FALSE(pose_is_free(open, {0.1, 0.5, 0.0}, robot, 0.0));
  EXPECT_TRUE(pose_is_free(open, {0.1, 0.5, 0.0}, robot, 0.0, false));
}

TEST(Simulation, StartInOrNearAWallThrowsWithPoseAndReason) {
  const OccupancyGrid grid = test::room(40, 40);
  try {
    Simulation sim(grid, SimConfig{}, {0.02, 1.0, 0.0}, 1);
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.field(), "start");
    EXPECT_NE(what.find("(0.02, 1, 0)"), std::string::npos) << what;
    EXPECT_NE(what.find("occupied"), std::string::npos) << what;
  }
  EXPECT_THROW(Simulation(grid, SimConfig{}, {0.2, 1.0, 0.0}, 1), ParameterError);  // 0.15 m from the face
  EXPECT_NO_THROW(Simulation(grid, SimConfig{}, {1.0, 1.0, 0.0}, 1));
}

TEST(FootprintFreeMask, AgreesWithPoseIsFreeAtCellCentres) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    ????????????????????
    ?..........#.......?
    ?..........#.......?
    ?....##....#.......?
    ?....##............?
    ?..................?
    ?.........?........?
    ?..................?
    ????????????????????
  )", 0.05);
  RobotDescription robot;
  robot.length = robot.width = 0.1;  // radius ~0.0707 m, about 1.4 cells
  for (bool unknown_solid : {true, false}) {
    std::vector<std::uint8_t> mask;
    footprint_free_mask(grid, robot.circumscribed_radius() + 0.01, unknown_solid, mask);
    for (std::size_t i = 0; i < grid.geometry.size(); ++i) {
      const Vec2 c = grid.geometry.center(grid.geometry.cell(i));
      EXPECT_EQ(mask[i] != 0, pose_is_free(grid, {c.x(), c.y(), 0.0}, robot, 0.01, unknown_solid)) << i;
    }
  }
}

// footprint_free_mask as it was computed before the row-distance version: every (row offset,
// cell) pair tested with prefix counts of solid cells.
std::vector<std::uint8_t> prefix_count_mask(const OccupancyGrid& grid, double radius_m, bool unknown_as_solid) {
  const int w = grid.width(), h = grid.height();
  std::vector<std::uint8_t> mask(grid.geometry.size(), 0);
  const double rho = radius_m / grid.geometry.resolution;
  const int reach = static_cast<int>(std::ceil(rho + 0.5));
  std::vector<int> half_width(2 * reach + 1, -1);
  for (int dy = -reach; dy <= reach; ++dy) {
    const double ey = std::max(0.0, std::abs(dy) - 0.5);
    if (ey >= rho) continue;
    const double span = std::sqrt(rho * rho - ey * ey);
    int dx = 0;
    while (std::max(0.0, dx + 0.5) < span) ++dx;
    half_width[dy + reach] = dx;
  }
  std::vector<int> prefix(static_cast<std::size_t>(w + 1) * h, 0);
  for (int y = 0; y < h; ++y) {
    int* p = &prefix[static_cast<std::size_t>(y) * (w + 1)];
    for (int x = 0; x < w; ++x) p[x + 1] = p[x] + (is_solid_cell(grid, {x, y}, unknown_as_solid) ? 1 : 0);
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bool blocked = false;
      for (int dy = -reach; dy <= reach && !blocked; ++dy) {
        const int hw = half_width[dy + reach];
        if (hw < 0) continue;
        const int yy = y + dy;
        const bool off_x = x - hw < 0 || x + hw >= w;
        if (yy < 0 || yy >= h || off_x) {
          if (unknown_as_solid) blocked = true;
          if (yy < 0 || yy >= h) continue;
        }
        const int* p = &prefix[static_cast<std::size_t>(yy) * (w + 1)];
        blocked = blocked || p[std::min(x + hw, w - 1) + 1] - p[std::max(x - hw, 0)] > 0;
      }
      mask[grid.geometry.index({x, y})] = blocked ? 0 : 1;
    }
  return mask;
}

TEST(FootprintFreeMask, EqualsThePrefixCountMaskOnRandomGrids) {
  Rng rng(77);
  for (int k = 0; k < 40; ++k) {
    const int w = 1 + static_cast<int>(rng.uniform_int(90)), h = 1 + static_cast<int>(rng.uniform_int(90));
    OccupancyGrid grid(GridGeometry{w, h, 0.05, {0.0, 0.0}}, OccupancyGrid::kFree);
    const double density = rng.uniform(0.0, 0.08);
    for (std::int8_t& v : grid.data) {
      const double u = rng.uniform();
      if (u < density) v = OccupancyGrid::kOccupied;
      else if (u < 1.5 * density) v = OccupancyGrid::kUnknown;
    }
    for (bool unknown_solid : {true, false})
      for (double radius : {0.0, 0.01, 0.07, 0.2, 0.36, 1.3}) {
        std::vector<std::uint8_t> mask{9, 9};
        footprint_free_mask(grid, radius, unknown_solid, mask);
        ASSERT_EQ(mask, prefix_count_mask(grid, radius, unknown_solid))
            << "grid " << k << " (" << w << " x " << h << "), radius " << radius << ", unknown solid " << unknown_solid;
      }
  }
}

TEST(RandomStartPose, InTheLargestRegionAndSeeded) {
  // A big room (left) and a small one (right) joined by a gap too narrow for the robot.
  OccupancyGrid grid = test::room(60, 30);
  for (int y = 0; y < 30; ++y) grid.at({40, y}) = OccupancyGrid::kOccupied;
  grid.at({40, 15}) = OccupancyGrid::kFree;
  const RobotDescription robot;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    const Pose2 p = random_start_pose(grid, robot, rng, 0.1);
    EXPECT_LT(p.x, 2.0) << "seed " << seed;  // the big room lies left of the wall at x = 2.0
    EXPECT_TRUE(pose_is_free(grid, p, robot, 0.1));
    EXPECT_GE(p.yaw, -M_PI);
    EXPECT_LT(p.yaw, M_PI);
    Rng again(seed);
    const Pose2 q = random_start_pose(grid, robot, again, 0.1);
    EXPECT_EQ(p.x, q.x);
    EXPECT_EQ(p.y, q.y);
    EXPECT_EQ(p.yaw, q.yaw);
  }
  Rng a(1), b(2);
  const Pose2 pa = random_start_pose(grid, robot, a), pb = random_start_pose(grid, robot, b);
  EXPECT_TRUE(pa.x != pb.x || pa.y != pb.y);
}

TEST(RandomStartPose, ThrowsWhenNothingFits) {
  const OccupancyGrid grid = test::room(8, 8);  // 0.3 m inside: too small for a 0.42 m disc
  Rng rng(1);
  EXPECT_THROW(random_start_pose(grid, RobotDescription{}, rng), Error);
}

}  // namespace
}  // namespace fhdrl
