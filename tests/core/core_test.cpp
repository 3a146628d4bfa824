#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/grid_geometry.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/core/types.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace fhdrl {
namespace {

TEST(GridGeometry, WorldCellRoundTrip) {
  GridGeometry g{10, 20, 0.5, {-1.0, 2.0}};
  EXPECT_EQ(g.cell_of({-1.0, 2.0}), (Cell{0, 0}));
  EXPECT_EQ(g.cell_of({-0.76, 2.49}), (Cell{0, 0}));
  EXPECT_EQ(g.cell_of({-0.5, 2.5}), (Cell{1, 1}));
  EXPECT_EQ(g.cell_of({-1.01, 2.0}), (Cell{-1, 0}));
  const Vec2 c = g.center({3, 4});
  EXPECT_DOUBLE_EQ(c.x(), -1.0 + 3.5 * 0.5);
  EXPECT_DOUBLE_EQ(c.y(), 2.0 + 4.5 * 0.5);
  EXPECT_EQ(g.cell_of(c), (Cell{3, 4}));
  EXPECT_EQ(g.index({3, 4}), 4u * 10u + 3u);
  EXPECT_EQ(g.cell(43), (Cell{3, 4}));
  EXPECT_FALSE(g.contains(Cell{10, 0}));
  EXPECT_TRUE(g.contains(Cell{9, 19}));
}

TEST(CellRect, UnionClipInflate) {
  CellRect a{1, 1, 3, 3}, b{2, 0, 5, 2}, none{};
  EXPECT_EQ(a.united(b), (CellRect{1, 0, 5, 3}));
  EXPECT_EQ(none.united(a), a);
  EXPECT_EQ(a.inflated(1), (CellRect{0, 0, 4, 4}));
  EXPECT_EQ(a.clipped(b), (CellRect{2, 1, 3, 2}));
  EXPECT_TRUE((CellRect{2, 2, 2, 5}).empty());
}

TEST(AsciiGrid, TopLineIsLargestY) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    #?.
    ...
  )");
  ASSERT_EQ(grid.width(), 3);
  ASSERT_EQ(grid.height(), 2);
  EXPECT_TRUE(grid.is_occupied({0, 1}));
  EXPECT_TRUE(grid.is_unknown({1, 1}));
  EXPECT_TRUE(grid.is_free({2, 1}));
  EXPECT_TRUE(grid.is_free({0, 0}));
  EXPECT_EQ(grid_to_ascii(grid), "#?.\n...\n");
  const CellCounts n = count_cells(grid);
  EXPECT_EQ(n.free, 4u);
  EXPECT_EQ(n.occupied, 1u);
  EXPECT_EQ(n.unknown, 1u);
}

TEST(AsciiGrid, BadCharacterNamesRowAndColumn) {
  try {
    grid_from_ascii("..\n.x\n");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("row 1 column 1"), std::string::npos) << e.what();
  }
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferent) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    (void)c;
  }
  EXPECT_NE(Rng(42).next_u64(), Rng(43).next_u64());
}

TEST(Rng, UniformAndNormalMoments) {
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum2 = 0, nsum = 0, nsum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
    const double z = rng.normal();
    nsum += z;
    nsum2 += z * z;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sum2 / n - 0.25, 1.0 / 12.0, 0.003);
  EXPECT_NEAR(nsum / n, 0.0, 0.01);
  EXPECT_NEAR(nsum2 / n, 1.0, 0.015);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(rng.uniform_int(7), 7u);
}

TEST(Angles, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(0.3), 0.3, 1e-15);
}

TEST(Require, MessageNamesFieldAndValue) {
  EXPECT_NO_THROW(require(true, "x", "positive", 1.0));
  try {
    require(false, "lidar.range_max", "> range_min", -2.5);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "lidar.range_max");
    EXPECT_NE(std::string(e.what()).find("-2.5"), std::string::npos);
  }
}

}  // namespace
}  // namespace fhdrl

#include <fhdrl/core/pose_text.hpp>

namespace fhdrl {
namespace {

TEST(PoseText, ParsesXYYawAndRejectsEverythingElse) {
  const Pose2 p = parse_pose("1.5,-2,0.25", "--pose");
  EXPECT_DOUBLE_EQ(p.x, 1.5);
  EXPECT_DOUBLE_EQ(p.y, -2.0);
  EXPECT_DOUBLE_EQ(p.yaw, 0.25);
  for (const char* bad : {"1,2", "1;2;3", "1,2,3,4", "1,x,0", "1,2,nan", "", "1,2,3 extra"}) {
    try {
      parse_pose(bad, "--start");
      ADD_FAILURE() << bad;
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.field(), "--start");
    }
  }
}

}  // namespace
}  // namespace fhdrl
