#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/grid_geometry.hpp>
#include <fhdrl/core/grid_line.hpp>
#include <fhdrl/core/robot_description.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/core/types.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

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

TEST(PoseText, ParsesANumberPairAndRejectsEverythingElse) {
  const auto [a, b] = parse_number_pair("0.05,2", "--localization-error");
  EXPECT_DOUBLE_EQ(a, 0.05);
  EXPECT_DOUBLE_EQ(b, 2.0);
  for (const char* bad : {"1", "1;2", "1,2,3", "x,1", "1,inf", "", "1,2 extra"}) {
    try {
      parse_number_pair(bad, "--localization-error");
      ADD_FAILURE() << bad;
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.field(), "--localization-error");
    }
  }
}

TEST(GridRay, VisitsTheCellsARayCrossesInOrderWithTiesInY) {
  // From (0.5, 0.5) towards (+2, +1): boundaries x = 1, 2 at t = 0.25, 0.75; y = 1 at t = 0.5.
  GridRay ray = GridRay::in_cells(0.5, 0.5, 2.0, 1.0);
  std::vector<Cell> cells{ray.cell};
  std::vector<double> entered;
  while (ray.exit_t() <= 1.0) {
    entered.push_back(ray.exit_t());
    ray.advance();
    cells.push_back(ray.cell);
  }
  EXPECT_EQ(cells, (std::vector<Cell>{{0, 0}, {1, 0}, {1, 1}, {2, 1}}));
  EXPECT_EQ(entered, (std::vector<double>{0.25, 0.5, 0.75}));
  // Exactly through the corner (1, 1): both boundaries at t = 0.5, and y goes first.
  GridRay diagonal = GridRay::in_cells(0.5, 0.5, 1.0, 1.0);
  EXPECT_EQ(diagonal.t_x, diagonal.t_y);
  EXPECT_EQ(diagonal.advance(), 0);
  EXPECT_EQ(diagonal.cell, (Cell{0, 1}));
  EXPECT_EQ(diagonal.advance(), 1);
  EXPECT_EQ(diagonal.cell, (Cell{1, 1}));
  // A ray along -x never steps in y and its y boundary is never reached.
  GridRay left = GridRay::in_cells(2.25, 0.5, -1.0, 0.0);
  EXPECT_EQ(left.step_y, 0);
  EXPECT_DOUBLE_EQ(left.exit_t(), 0.25);
  left.advance();
  left.advance();
  EXPECT_EQ(left.cell, (Cell{0, 0}));
}

TEST(GridRay, MetresAndCellsAgreeOnAGridWithAnOrigin) {
  GridGeometry g;
  g.resolution = 0.1;
  g.origin = Vec2(-1.0, 2.0);
  g.width = g.height = 50;
  const Vec2 from(-0.73, 2.41), dir = Vec2(0.8, -0.6);
  GridRay metres = GridRay::in_metres(g, from.x(), from.y(), dir.x(), dir.y(), g.cell_of(from));
  GridRay cells = GridRay::in_cells((from.x() - g.origin.x()) / g.resolution, (from.y() - g.origin.y()) / g.resolution,
                                    dir.x(), dir.y());
  EXPECT_EQ(metres.cell, cells.cell);
  for (int k = 0; k < 20; ++k) {
    EXPECT_NEAR(metres.exit_t(), cells.exit_t() * g.resolution, 1e-9) << k;
    metres.advance();
    cells.advance();
    EXPECT_EQ(metres.cell, cells.cell) << k;
  }
}

TEST(WalkBresenham, VisitsBothEndsAndStopsWhenAsked) {
  std::vector<Cell> line;
  EXPECT_TRUE(walk_bresenham(Cell{0, 0}, Cell{4, 2}, [&](Cell c) {
    line.push_back(c);
    return true;
  }));
  // By hand: err starts at dx + dy = 2; each step moves x while 2·err >= dy, y while 2·err <= dx.
  EXPECT_EQ(line, (std::vector<Cell>{{0, 0}, {1, 1}, {2, 1}, {3, 2}, {4, 2}}));
  int visited = 0;
  EXPECT_FALSE(walk_bresenham(Cell{3, 3}, Cell{3, -3}, [&](Cell c) { return ++visited, c.y > 1; }));
  EXPECT_EQ(visited, 3);  // (3,3), (3,2), (3,1) — stopped there
}

TEST(Text, FormatsJoinsAndSplits) {
  EXPECT_EQ(format_fixed(3.14159, 2), "3.14");
  EXPECT_EQ(format_general(0.5), "0.5");
  EXPECT_EQ(format_general(1.0 / 3.0, 3), "0.333");
  EXPECT_EQ(join({"a", "b", "c"}, ", "), "a, b, c");
  EXPECT_EQ(join({}, ", "), "");
  EXPECT_EQ(split("a,,b", ','), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(split_nonempty("a,,b,", ','), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(split("", ',').empty());
}

TEST(RobotDescription, FootprintMustHoldTheBox) {
  RobotDescription r;
  EXPECT_NEAR(r.circumscribed_radius(), 0.5 * std::hypot(0.281, 0.306), 1e-12);
  EXPECT_NO_THROW(r.validate());
  r.footprint_radius = 0.19;
  try {
    r.validate();
    FAIL() << "a footprint disc smaller than the body must be refused";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "robot.footprint_radius");
  }
}

}  // namespace
}  // namespace fhdrl
