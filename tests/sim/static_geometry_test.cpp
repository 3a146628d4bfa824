#include "sim/sim_test_util.hpp"

#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/sim/simulation.hpp>
#include <fhdrl/sim/start_pose.hpp>
#include <fhdrl/sim/static_geometry.hpp>

#include <gtest/gtest.h>

namespace fhdrl {
namespace {

// Every solid cell covered exactly once, nothing else covered, every rectangle on the grid.
void expect_exact_cover(const OccupancyGrid& grid, const std::vector<CellRect>& rects, bool unknown_as_solid) {
  std::vector<int> cover(grid.geometry.size(), 0);
  for (const CellRect& r : rects) {
    ASSERT_FALSE(r.empty());
    ASSERT_TRUE(r.x0 >= 0 && r.y0 >= 0 && r.x1 <= grid.width() && r.y1 <= grid.height());
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) ++cover[grid.geometry.index({x, y})];
  }
  for (std::size_t i = 0; i < cover.size(); ++i) {
    const bool solid = is_solid_cell(grid, grid.geometry.cell(i), unknown_as_solid);
    ASSERT_EQ(cover[i], solid ? 1 : 0) << "cell " << grid.geometry.cell(i).x << "," << grid.geometry.cell(i).y;
  }
}

TEST(MergeSolidCells, HandDrawnShape) {
  // Bottom row is y = 0: a 3-wide run below a 2-wide column of two rows, and a lone unknown.
  const OccupancyGrid grid = grid_from_ascii(R"(
    ##..?
    ##...
    ###..
  )");
  const auto rects = merge_solid_cells(grid, /*unknown_as_solid=*/false);
  ASSERT_EQ(rects.size(), 2u);
  EXPECT_EQ(rects[0], (CellRect{0, 0, 3, 1}));
  EXPECT_EQ(rects[1], (CellRect{0, 1, 2, 3}));
  const auto with_unknown = merge_solid_cells(grid, true);
  EXPECT_EQ(with_unknown.size(), 3u);
  expect_exact_cover(grid, with_unknown, true);
  EXPECT_EQ(count_solid_cells(grid, false), 7u);
  EXPECT_EQ(count_solid_cells(grid, true), 8u);
}

TEST(MergeSolidCells, RandomGridsCoveredExactly) {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    OccupancyGrid grid(GridGeometry{1 + static_cast<int>(rng.uniform_int(30)), 1 + static_cast<int>(rng.uniform_int(30)),
                                    0.05, {0.0, 0.0}});
    for (auto& v : grid.data) {
      const double u = rng.uniform();
      v = u < 0.4 ? OccupancyGrid::kOccupied : u < 0.6 ? OccupancyGrid::kUnknown : u < 0.7 ? 70 : 0;
    }
    expect_exact_cover(grid, merge_solid_cells(grid, false), false);
    expect_exact_cover(grid, merge_solid_cells(grid, true), true);
  }
}

TEST(BoundaryRects, EncloseTheGridFromOutside) {
  const GridGeometry g{4, 3, 0.05, {0.0, 0.0}};
  const auto rects = boundary_rects(g, 2);
  ASSERT_EQ(rects.size(), 4u);
  // The ring [-2, 6) x [-2, 5) minus the grid, each outside cell exactly once.
  for (int y = -2; y < 5; ++y) {
    for (int x = -2; x < 6; ++x) {
      int n = 0;
      for (const CellRect& r : rects) n += r.contains({x, y});
      EXPECT_EQ(n, g.contains(Cell{x, y}) ? 0 : 1) << x << "," << y;
    }
  }
}

TEST(MergeSolidCells, RealMapNeedsFarFewerFixturesThanCells) {
  const auto path = test::shared_map("tb3_world");
  if (!path) GTEST_SKIP() << "FHDRL_SHARED_MAPS/tb3_world.yaml not available";
  const OccupancyGrid grid = load_map(*path).grid;
  const auto rects = merge_solid_cells(grid, true);
  expect_exact_cover(grid, rects, true);
  const std::size_t cells = count_solid_cells(grid, true);
  EXPECT_GT(cells, 10000u);
  EXPECT_LT(rects.size() * 10, cells) << rects.size() << " rectangles for " << cells << " cells";

  Rng rng(3);
  const Pose2 start = random_start_pose(grid, RobotDescription{}, rng);
  Simulation sim(grid, SimConfig{}, start, 1);
  EXPECT_EQ(sim.static_fixture_count(), rects.size() + 4);  // plus the boundary ring
  EXPECT_EQ(sim.occupied_cell_count(), cells);

  // Rays through Box2D's fixtures see exactly the cells the grid walk sees: the fixtures are the map.
  SimConfig via_box2d;
  via_box2d.lidar.use_broadphase = true;
  for (int k = 0; k < 3; ++k) {
    const Pose2 p = random_start_pose(grid, RobotDescription{}, rng);
    Simulation a(grid, SimConfig{}, p, 1), b(grid, via_box2d, p, 1);
    const LaserScan& ra = a.cast_scan();
    const LaserScan& rb = b.cast_scan();
    int hits = 0;
    for (std::size_t i = 0; i < ra.size(); ++i) {
      ASSERT_EQ(LaserScan::is_hit(ra.ranges[i]), LaserScan::is_hit(rb.ranges[i])) << "beam " << i;
      if (!LaserScan::is_hit(ra.ranges[i])) continue;
      ++hits;
      EXPECT_NEAR(ra.ranges[i], rb.ranges[i], 1e-3) << "beam " << i;
    }
    EXPECT_GT(hits, 0);
  }
}

}  // namespace
}  // namespace fhdrl
