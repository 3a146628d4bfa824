#include <fhdrl/core/rng.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>
#include <fhdrl/frontier/incremental_frontiers.hpp>

#include <gtest/gtest.h>

#include <string>

namespace fhdrl {
namespace {

// Field for field: the cells in order, and the geometry the detector computes from them.
void expect_same(const std::vector<Frontier>& got, const std::vector<Frontier>& want, const std::string& where) {
  ASSERT_EQ(got.size(), want.size()) << where;
  for (std::size_t k = 0; k < want.size(); ++k) {
    ASSERT_EQ(got[k].cells.size(), want[k].cells.size()) << where << ", frontier " << k;
    for (std::size_t j = 0; j < want[k].cells.size(); ++j)
      ASSERT_EQ(got[k].cells[j], want[k].cells[j]) << where << ", frontier " << k << ", cell " << j;
    EXPECT_EQ(got[k].centroid, want[k].centroid) << where;
    EXPECT_EQ(got[k].farthest, want[k].farthest) << where;
    EXPECT_EQ(got[k].radius_m, want[k].radius_m) << where;
    EXPECT_EQ(got[k].length_m, want[k].length_m) << where;
  }
}

std::int8_t random_value(Rng& rng, double unknown, double occupied) {
  const double u = rng.uniform();
  if (u < unknown) return OccupancyGrid::kUnknown;
  return u < unknown + occupied ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
}

TEST(IncrementalFrontierDetector, EqualsAFullDetectionAfterEveryRandomChange) {
  // Mostly free grids with unknown and occupied specks (long, branching clusters that changes
  // split and join), changed in random rectangles, some touching the edges, some sticking out.
  Rng rng(31);
  const FrontierConfig configs[] = {{0.0, 1.5, 0.5, 1.0}, {0.15, 1.5, 0.5, 0.5}, {0.3, 1.5, 0.5, 0.5, 0.1}};
  for (int trial = 0; trial < 24; ++trial) {
    const FrontierConfig& config = configs[trial % 3];
    const int w = 8 + static_cast<int>(rng.uniform_int(60)), h = 8 + static_cast<int>(rng.uniform_int(50));
    OccupancyGrid grid(GridGeometry{w, h, 0.05, {0.0, 0.0}});
    for (auto& v : grid.data) v = random_value(rng, 0.1, 0.05);
    IncrementalFrontierDetector incremental(config);
    FrontierDetector full(config);
    incremental.update(grid, {});  // the first update is a full detection
    expect_same(incremental.frontiers(), full.cluster(grid), "trial " + std::to_string(trial) + ", start");
    for (int step = 0; step < 40; ++step) {
      const int x0 = static_cast<int>(rng.uniform_int(w + 4)) - 2, y0 = static_cast<int>(rng.uniform_int(h + 4)) - 2;
      const int rw = 1 + static_cast<int>(rng.uniform_int(12)), rh = 1 + static_cast<int>(rng.uniform_int(12));
      const CellRect r{x0, y0, x0 + rw, y0 + rh};
      // Unknown turned known (a scan), or back (an eraser), or walls appearing.
      const double unknown = step % 3 == 0 ? 0.6 : 0.05, occupied = step % 4 == 0 ? 0.3 : 0.05;
      for (int y = std::max(r.y0, 0); y < std::min(r.y1, h); ++y)
        for (int x = std::max(r.x0, 0); x < std::min(r.x1, w); ++x)
          grid.at({x, y}) = random_value(rng, unknown, occupied);
      incremental.update(grid, r);
      const std::string where = "trial " + std::to_string(trial) + ", step " + std::to_string(step);
      expect_same(incremental.frontiers(), full.cluster(grid), where);
      ASSERT_EQ(incremental.size(), full.cluster(grid).size()) << where;
    }
  }
}

TEST(IncrementalFrontierDetector, ARectangleThatMissesTheChangeLeavesItUnseen) {
  // The contract is that cells outside the rectangle did not change: a change reported elsewhere
  // is not found (so the test above would fail for a detector that ignored its rectangle).
  OccupancyGrid grid(GridGeometry{20, 10, 0.05, {0.0, 0.0}}, OccupancyGrid::kFree);
  IncrementalFrontierDetector incremental(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  incremental.reset(grid);
  EXPECT_EQ(incremental.size(), 0u);
  grid.at({15, 5}) = OccupancyGrid::kUnknown;
  incremental.update(grid, CellRect{0, 0, 3, 3});
  EXPECT_EQ(incremental.size(), 0u);
  incremental.update(grid, CellRect{15, 5, 16, 6});
  ASSERT_EQ(incremental.size(), 1u);
  EXPECT_EQ(incremental.frontiers()[0].cells.size(), 4u) << "the four free 4-neighbours of the unknown cell";
}

TEST(IncrementalFrontierDetector, AnotherGeometryStartsOver) {
  OccupancyGrid small(GridGeometry{6, 6, 0.05, {0.0, 0.0}}, OccupancyGrid::kFree);
  small.at({3, 3}) = OccupancyGrid::kUnknown;
  IncrementalFrontierDetector incremental(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  incremental.update(small, {});
  EXPECT_EQ(incremental.size(), 1u);
  OccupancyGrid big(GridGeometry{9, 6, 0.05, {0.0, 0.0}}, OccupancyGrid::kFree);
  incremental.update(big, {});
  EXPECT_EQ(incremental.size(), 0u);
}

}  // namespace
}  // namespace fhdrl
