// The full-knowledge reference tour (an upper bound on the optimal watchman route) on hand-drawn maps.
#include <fhdrl/benchmark/reference_tour.hpp>
#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/explorable_area.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace fhdrl {
namespace {

// Rooms of `width` x `height` free cells side by side, walled around and between, each wall between
// two rooms with a door of `door` cells centred on it. 0.05 m cells, origin (0, 0): room k's
// interior spans cells x = 1 + k*(width+1) .. k*(width+1) + width.
std::string rooms(int count, int width, int height, int door = 0) {
  const int w = count * (width + 1) + 1;
  const int door_lo = (height - door) / 2 + 1, door_hi = door_lo + door;  // interior rows [lo, hi)
  std::string text;
  for (int row = height + 1; row >= 0; --row) {  // first text line = top row
    for (int x = 0; x < w; ++x) {
      const bool border = row == 0 || row == height + 1 || x == 0 || x == w - 1;
      const bool wall = x % (width + 1) == 0 && !(row >= door_lo && row < door_hi);
      text += border || wall ? '#' : '.';
    }
    text += '\n';
  }
  return text;
}

TEST(ReferenceTour, OneRoomWithinRangeNeedsOnlyTheStart) {
  // 2.0 m x 1.5 m of free space, everything within 1.3 m of its centre: the start sees it all.
  const OccupancyGrid grid = grid_from_ascii(rooms(1, 40, 30));
  const Pose2 start{1.05, 0.80, 0.0};
  const ExplorationConfig config;
  const ReferenceTour tour = reference_tour(grid, config, start, ReferenceTourConfig{});
  ASSERT_EQ(tour.viewpoints.size(), 1u);
  EXPECT_NEAR(tour.viewpoints[0].x(), 1.05, 1e-12);
  EXPECT_DOUBLE_EQ(tour.distance_m, 0.0);
  EXPECT_DOUBLE_EQ(tour.time_s, 0.0);
  EXPECT_TRUE(tour.reached_target);
  EXPECT_GE(tour.covered_fraction, 0.99);
  EXPECT_EQ(tour.explorable_cells, ExplorableArea(grid, start, config.inflation).cell_count());
  EXPECT_GT(tour.candidates, 1u);
}

TEST(ReferenceTour, CorridorLongerThanTheRangeIsDrivenAlong) {
  // 12 m x 0.8 m; the start at x = 0.5 m sees at most to x = 4.0 m, and one more view spans at
  // most 7 m, so at least two more viewpoints; the last must be within 3.5 m of the far end
  // (x = 12.05 m), so the route is at least 12.05 - 3.5 - 0.5 m; ordered along the corridor it is
  // at most the corridor's length.
  const OccupancyGrid grid = grid_from_ascii(rooms(1, 240, 16));
  const Pose2 start{0.5, 0.45, 0.0};
  const ReferenceTour tour = reference_tour(grid, ExplorationConfig{}, start, ReferenceTourConfig{});
  EXPECT_TRUE(tour.reached_target);
  EXPECT_GE(tour.covered_fraction, 0.99);
  EXPECT_GE(tour.viewpoints.size(), 3u);
  EXPECT_GE(tour.distance_m, 12.05 - 3.5 - 0.5 - 0.05);
  EXPECT_GE(tour.distance_m, 12.0 - 2 * 3.5);
  EXPECT_LE(tour.distance_m, 12.0);
  EXPECT_NEAR(tour.time_s, tour.distance_m / 0.26, 1e-9);
  // Visited in order along the corridor: x never goes back.
  for (std::size_t k = 1; k < tour.viewpoints.size(); ++k)
    EXPECT_GE(tour.viewpoints[k].x(), tour.viewpoints[k - 1].x()) << "viewpoint " << k;
}

TEST(ReferenceTour, TwoRoomsNeedTheDoorCrossed) {
  // Two 2 m x 2 m rooms, the wall between at x = 2.05..2.10 m with a 0.8 m door: the corners of the
  // second room behind the wall are out of sight from the first, so a viewpoint lies beyond the
  // wall, at least 2.10 - 1.0 m of driving from the start.
  const OccupancyGrid grid = grid_from_ascii(rooms(2, 40, 40, 16));
  const Pose2 start{1.0, 1.05, 0.0};
  const ReferenceTour tour = reference_tour(grid, ExplorationConfig{}, start, ReferenceTourConfig{});
  EXPECT_TRUE(tour.reached_target);
  EXPECT_GE(tour.covered_fraction, 0.99);
  bool crossed = false;
  for (const Vec2& p : tour.viewpoints) crossed = crossed || p.x() > 2.10;
  EXPECT_TRUE(crossed);
  EXPECT_GE(tour.distance_m, 2.10 - 1.0);
  EXPECT_LE(tour.distance_m, 4.0);  // at most across the second room and back halfway
}

TEST(ReferenceTour, ALowerTargetNeedsNoMoreDriving) {
  const OccupancyGrid grid = grid_from_ascii(rooms(1, 240, 16));
  const Pose2 start{0.5, 0.45, 0.0};
  ReferenceTourConfig half;
  half.coverage_target = 0.5;
  const ReferenceTour full = reference_tour(grid, ExplorationConfig{}, start, ReferenceTourConfig{});
  const ReferenceTour part = reference_tour(grid, ExplorationConfig{}, start, half);
  EXPECT_GE(part.covered_fraction, 0.5);
  EXPECT_LE(part.distance_m, full.distance_m);
  EXPECT_LT(part.viewpoints.size(), full.viewpoints.size());
}

TEST(ReferenceTour, BadFieldsThrowNamingTheField) {
  const auto throws_naming = [](ReferenceTourConfig c, const std::string& field) {
    try {
      c.validate();
      ADD_FAILURE() << field << " was accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos);
    }
  };
  ReferenceTourConfig c;
  c.viewpoint_spacing_m = 0.0;
  throws_naming(c, "viewpoint_spacing_m");
  c = {};
  c.coverage_target = 1.5;
  throws_naming(c, "coverage_target");
  c = {};
  c.coverage_target = 0.0;
  throws_naming(c, "coverage_target");
  c = {};
  c.lidar_range_m = -1.0;
  throws_naming(c, "lidar_range_m");
  c = {};
  c.lidar_rays = 0;
  throws_naming(c, "lidar_rays");
  c = {};
  c.top_speed_mps = 0.0;
  throws_naming(c, "top_speed_mps");
  EXPECT_NO_THROW(ReferenceTourConfig{}.validate());

  const OccupancyGrid grid = grid_from_ascii(rooms(1, 40, 30));
  ReferenceTourConfig bad;
  bad.lidar_rays = 0;
  EXPECT_THROW(reference_tour(grid, ExplorationConfig{}, Pose2{1.05, 0.8, 0.0}, bad), ParameterError);
  EXPECT_THROW(reference_tour(grid, ExplorationConfig{}, Pose2{0.02, 0.02, 0.0}, ReferenceTourConfig{}),
               ParameterError);  // in the wall
}

TEST(ReferenceTour, ConfigFollowsTheTrialsRobotAndLidar) {
  ExplorationConfig config;
  config.sim.lidar.range_max = 2.0;
  config.sim.lidar.beams = 180;
  config.sim.robot.max_v = 0.2;
  const ReferenceTourConfig r = reference_tour_config(config);
  EXPECT_DOUBLE_EQ(r.lidar_range_m, 2.0);
  EXPECT_EQ(r.lidar_rays, 180);
  EXPECT_DOUBLE_EQ(r.top_speed_mps, 0.2);
  EXPECT_DOUBLE_EQ(r.viewpoint_spacing_m, 0.35);
  EXPECT_DOUBLE_EQ(r.coverage_target, 0.99);
}

TEST(ReferenceTour, CsvHasOneLinePerMapAndSeed) {
  const std::string csv = reference_csv({{"scenario1", 2, 12.3456, 47.48, 5}});
  EXPECT_EQ(csv, "map,seed,reference_distance_m,reference_time_s,viewpoints\nscenario1,2,12.346,47.48,5\n");
}

}  // namespace
}  // namespace fhdrl
