#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>
#include <fhdrl/scoring/distance_score.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>
#include <fhdrl/scoring/heuristic_config.hpp>
#include <fhdrl/scoring/occupancy_score.hpp>

#include "scoring/scoring_maps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace fhdrl {
namespace {

// Costmap by hand: obstacle 254, unknown 255, free 0, and free cells 8-adjacent to an obstacle 253
// (a one-cell "inscribed" band standing in for inflation).
Costmap hand_costmap(const OccupancyGrid& grid) {
  const GridGeometry& g = grid.geometry;
  Costmap c(g);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      std::uint8_t v = Costmap::kFreeSpace;
      if (grid.is_unknown({x, y})) v = Costmap::kNoInformation;
      else if (grid.is_occupied({x, y})) v = Costmap::kLethal;
      else
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if (g.contains(Cell{x + dx, y + dy}) && grid.is_occupied({x + dx, y + dy})) v = Costmap::kInscribed;
      c.at({x, y}) = v;
    }
  return c;
}

std::vector<Frontier> frontiers_of(const OccupancyGrid& grid, const Costmap& cm, const Pose2& robot) {
  FrontierDetector det(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  return det.detect(grid, cm, robot);
}

long double reference_D(long double d, long double a, long double b) {
  const long double e = std::exp(d / b);
  const long double csch = 1.0L / std::sinh(d / a);
  const long double x = e * (1.0L - csch);
  const long double sigma = 1.0L / (1.0L + std::exp(-x));
  return std::tanh(e * sigma);
}

TEST(DistanceScore, ZeroAndTinyDistancesGiveTheLimitWithoutNaN) {
  EXPECT_EQ(distance_score(0.0, 1.6, 4.9), 0.0);
  for (double d : {1e-300, 1e-100, 1e-12, 1e-6, 1e-3}) {
    const double v = distance_score(d, 1.6, 4.9);
    EXPECT_FALSE(std::isnan(v)) << d;
    EXPECT_GE(v, 0.0);
    EXPECT_LT(v, 1e-12) << d;
  }
}

TEST(DistanceScore, MonotoneOnAFineGridAndTendsToOne) {
  double prev = 0.0;
  for (int i = 1; i <= 40000; ++i) {
    const double d = i * 1e-3;  // 1 mm steps to 40 m
    const double v = distance_score(d, 1.6, 4.9);
    ASSERT_GE(v, prev) << "at d = " << d;
    ASSERT_LE(v, 1.0);
    prev = v;
  }
  EXPECT_GT(distance_score(20.0, 1.6, 4.9), 1.0 - 1e-12);
  EXPECT_EQ(distance_score(1e6, 1.6, 4.9), 1.0);  // exp overflow must still give the limit
}

TEST(DistanceScore, MatchesTheFormulaInLongDouble) {
  for (double d : {0.05, 0.3, 0.8, 1.0, 1.41, 2.0, 3.3, 5.0, 8.0}) {
    for (auto [a, b] : {std::pair{1.6, 4.9}, std::pair{1.0, 2.0}, std::pair{0.5, 10.0}}) {
      EXPECT_NEAR(distance_score(d, a, b), static_cast<double>(reference_D(d, a, b)), 1e-12)
          << "d=" << d << " a=" << a << " b=" << b;
    }
  }
  // A hand-checkable point: where sinh(d/α) = 1 the inner term is 0, σ = 1/2, D = tanh(e^(d/β)/2).
  const double d = 1.6 * std::asinh(1.0);
  EXPECT_NEAR(distance_score(d, 1.6, 4.9), std::tanh(std::exp(d / 4.9) / 2.0), 1e-12);
}

// The paper's three frontier types, 0.25 m cells, each map holding exactly one frontier.
const char* kClosedMap = R"(
  #############
  #...........#
  #...........#
  #...........#
  #...........#
  #.....???...#
  #.....???...#
  #.....???...#
  #...........#
  #...........#
  #...........#
  #...........#
  #############
)";
const char* kOpenWideMap = R"(
  ??????????????????
  ??????????????????
  #................#
  #................#
  #................#
  ##################
)";
const char* kDoorGapMap = R"(
  ????????????
  ####...#####
  #..........#
  #..........#
  #..........#
  ############
)";

double single_frontier_O(const char* map, const Pose2& robot) {
  const OccupancyGrid grid = grid_from_ascii(map, 0.25);
  const Costmap cm = hand_costmap(grid);
  const auto fs = frontiers_of(grid, cm, robot);
  EXPECT_EQ(fs.size(), 1u);
  return fs.empty() ? -1.0 : occupancy_score(fs.front(), cm);
}

TEST(OccupancyScore, ClosedFrontierHandComputed) {
  const OccupancyGrid grid = grid_from_ascii(kClosedMap, 0.25);
  const Costmap cm = hand_costmap(grid);
  const auto fs = frontiers_of(grid, cm, Pose2{0.4, 0.4, 0.0});
  ASSERT_EQ(fs.size(), 1u);
  const Frontier& f = fs[0];
  // The ring round the 3x3 pocket: 3 cells per side, corners excluded.
  ASSERT_EQ(f.cells.size(), 12u);
  EXPECT_NEAR(f.length_m, 3.0, 1e-12);
  EXPECT_NEAR(f.radius_m, std::sqrt(5.0) * 0.25, 1e-12);
  // Within √5 cells of the pocket centre: the 9 unknown cells (m = 0) and the 12 ring cells
  // (free, m = 1/255); no inflated cell is that close.
  const double expected = (12.0 / 255.0) / (M_PI * 5.0) / std::cosh(3.0);
  EXPECT_NEAR(occupancy_score(f, cm), expected, 1e-15);
}

TEST(OccupancyScore, DoorGapHandComputed) {
  const OccupancyGrid grid = grid_from_ascii(kDoorGapMap, 0.25);
  const Costmap cm = hand_costmap(grid);
  const auto fs = frontiers_of(grid, cm, Pose2{1.4, 0.6, 0.0});
  ASSERT_EQ(fs.size(), 1u);
  // 3 gap cells, r = 1 cell: the disc holds the gap centre (0 -> 1/255), the two gap cells beside
  // the door posts (253 -> 254/255), unknown above (0) and the free cell below (1/255).
  const double expected = ((1.0 + 254.0 + 254.0 + 1.0) / 255.0) / M_PI / std::cosh(0.75);
  EXPECT_NEAR(occupancy_score(fs[0], cm), expected, 1e-15);
}

TEST(OccupancyScore, PaperOrderingClosedBelowOpenWideBelowDoorGap) {
  const double closed = single_frontier_O(kClosedMap, Pose2{0.4, 0.4, 0.0});
  const double open = single_frontier_O(kOpenWideMap, Pose2{2.0, 0.4, 0.0});
  const double door = single_frontier_O(kDoorGapMap, Pose2{1.4, 0.6, 0.0});
  EXPECT_LT(closed, open);
  EXPECT_LT(open, door);
  EXPECT_GE(closed, 0.0);
  EXPECT_LE(door, 1.0);
}

TEST(OccupancyScore, SingleCellFrontierIsGuardedAndBounded) {
  Costmap cm(GridGeometry{5, 5, 0.1, {0.0, 0.0}}, Costmap::kLethal);
  Frontier f;
  f.cells = {{2, 2}};
  f.centroid = cm.geometry.center({2, 2});
  f.farthest = f.centroid;
  f.radius_m = 0.0;
  f.length_m = 0.1;
  const double o = occupancy_score(f, cm);
  EXPECT_TRUE(std::isfinite(o));
  // All lethal: the average clamps at 1, so O = sech(a_f).
  EXPECT_NEAR(o, 1.0 / std::cosh(0.1), 1e-15);
  EXPECT_TRUE(std::isfinite(occupancy_term_as_coded(f, cm)));
}

TEST(OccupancyScore, AsCodedUsesOneQuadrantOfRawValues) {
  // Uniform value v everywhere: the quarter disc x >= cx, y >= cy of radius 2 cells around the centre
  // of cell (5,5) holds offsets (0..2, 0..2) with dx²+dy² <= 4: 6 cells.
  const std::uint8_t v = 100;
  Costmap cm(GridGeometry{11, 11, 0.5, {0.0, 0.0}}, v);
  Frontier f;
  f.centroid = cm.geometry.center({5, 5});
  f.radius_m = 1.0;
  const double expected = 6.0 * (v + 1.0) / 25.5 / (M_PI * 4.0);
  EXPECT_NEAR(occupancy_term_as_coded(f, cm), expected, 1e-12);
}

TEST(HeuristicConfig, ValidateNamesFieldAndValue) {
  HeuristicConfig c;
  EXPECT_NO_THROW(c.validate());
  c.gamma = 1.5;
  try {
    c.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("gamma"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos);
  }
  c = HeuristicConfig{};
  c.alpha = 0.0;
  EXPECT_THROW(c.validate(), ParameterError);
  c = HeuristicConfig{};
  c.beta = -2.0;
  EXPECT_THROW(make_selector("fh", c), ParameterError);
}

TEST(Selectors, BadNameListsTheValidOnes) {
  try {
    make_selector("nearest");
    FAIL();
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    for (const std::string& n : selector_names()) EXPECT_NE(msg.find(n), std::string::npos) << n;
    EXPECT_NE(msg.find("nearest"), std::string::npos);
  }
  for (const std::string& n : selector_names()) EXPECT_EQ(make_selector(n)->name(), n);
}

// The paper's case study (its frontier figure, panel d): Frontier 1 is a door gap near the robot,
// Frontier 2 a closed frontier farther away. NF goes to 1; FH prefers 2.
const char* kCaseStudy = R"(
  ????????????????
  ######...#######
  #..............#
  #..............#
  #..............#
  #..............#
  #..............#
  #.......???....#
  #.......???....#
  #.......???....#
  #..............#
  #..............#
  ################
)";

TEST(Selectors, FhPrefersTheClosedFrontierOfTheCaseStudyNfTheNearDoorGap) {
  const OccupancyGrid grid = grid_from_ascii(kCaseStudy, 0.25);
  const Costmap cm = hand_costmap(grid);
  const Pose2 robot{grid.geometry.center({4, 9}).x(), grid.geometry.center({4, 9}).y(), 0.0};
  FrontierDetector det(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  const auto fs = det.detect(grid, cm, robot);
  ASSERT_EQ(fs.size(), 2u);
  const std::size_t door = fs[0].cells.size() == 3 ? 0 : 1;
  const std::size_t closed = 1 - door;
  ASSERT_EQ(fs[closed].cells.size(), 12u);
  const SelectionContext ctx{cm, robot, &det.path_distances()};

  const Selection fh = make_selector("fh")->select(fs, ctx);
  ASSERT_TRUE(fh.chosen.has_value());
  EXPECT_EQ(*fh.chosen, closed);
  // h recomputed here from its parts.
  for (std::size_t i = 0; i < fs.size(); ++i) {
    const double d = (fs[i].centroid - robot.position()).norm();
    const double D = static_cast<double>(reference_D(d, 1.6L, 4.9L));
    ASSERT_TRUE(fh.scores[i].D && fh.scores[i].O);
    EXPECT_NEAR(*fh.scores[i].D, D, 1e-12);
    EXPECT_NEAR(*fh.scores[i].O, occupancy_score(fs[i], cm), 1e-15);
    EXPECT_NEAR(fh.scores[i].h, 0.4 * D + 0.6 * *fh.scores[i].O, 1e-12);
  }
  const Selection nf = make_selector("nf")->select(fs, ctx);
  ASSERT_TRUE(nf.chosen.has_value());
  EXPECT_EQ(*nf.chosen, door);
  EXPECT_FALSE(nf.scores[0].D.has_value());
  EXPECT_FALSE(nf.scores[0].O.has_value());
}

TEST(Selectors, NfUsesPathNotEuclideanDistance) {
  // A (left) is Euclidean-nearer to the robot at (4,5) but the wall at x = 3 forces a detour;
  // B (top, x = 9..10) is farther as the crow flies and nearer by path. 1 m cells.
  const OccupancyGrid grid = grid_from_ascii(test::kDetourMap, 1.0);
  const Costmap cm = hand_costmap(grid);
  Costmap plain = cm;
  for (auto& v : plain.data)
    if (v == Costmap::kInscribed) v = Costmap::kFreeSpace;  // no inflation: the 1-cell corridors stay open
  const Pose2 robot{4.5, 5.5, 0.0};
  FrontierDetector det(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  const auto fs = det.detect(grid, plain, robot);
  ASSERT_EQ(fs.size(), 2u);
  const std::size_t a = fs[0].centroid.x() < 3.0 ? 0 : 1;
  const std::size_t b = 1 - a;
  ASSERT_LT((fs[a].centroid - robot.position()).norm(), (fs[b].centroid - robot.position()).norm());
  ASSERT_TRUE(fs[a].reachable() && fs[b].reachable());
  const Selection nf = make_selector("nf")->select(fs, SelectionContext{plain, robot, &det.path_distances()});
  ASSERT_TRUE(nf.chosen.has_value());
  EXPECT_EQ(*nf.chosen, b);
  EXPECT_DOUBLE_EQ(nf.scores[b].h, fs[b].path_distance_m);
  // Without the field the selector falls back to Frontier::path_distance_m, same answer.
  EXPECT_EQ(make_selector("nf")->select(fs, SelectionContext{plain, robot, nullptr}).chosen, nf.chosen);
}

TEST(Selectors, EverySelectorScoresEveryFrontierAndNeverChoosesAnUnreachableOne) {
  // The right room is sealed: its frontier is unreachable and, being large and open, would otherwise
  // tempt several selectors.
  const OccupancyGrid grid = grid_from_ascii(R"(
    ?????#??????????????
    .....#..............
    .....#..............
    .....#..............
    ####################
  )",
                                             0.25);
  Costmap cm = hand_costmap(grid);
  for (auto& v : cm.data)
    if (v == Costmap::kInscribed) v = Costmap::kFreeSpace;
  const Pose2 robot{0.3, 0.5, 0.0};
  FrontierDetector det(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  const auto fs = det.detect(grid, cm, robot);
  ASSERT_EQ(fs.size(), 2u);
  const std::size_t sealed = fs[0].centroid.x() > 1.5 ? 0 : 1;
  ASSERT_FALSE(fs[sealed].reachable());
  for (const std::string& name : selector_names()) {
    const Selection s = make_selector(name)->select(fs, SelectionContext{cm, robot, &det.path_distances()});
    ASSERT_EQ(s.scores.size(), fs.size()) << name;
    EXPECT_FALSE(s.scores[sealed].reachable) << name;
    EXPECT_TRUE(s.scores[1 - sealed].reachable) << name;
    ASSERT_TRUE(s.chosen.has_value()) << name;
    EXPECT_EQ(*s.chosen, 1 - sealed) << name;
  }
  // Only the sealed frontier: nothing is chosen.
  const std::vector<Frontier> only_sealed{fs[sealed]};
  for (const std::string& name : selector_names())
    EXPECT_FALSE(make_selector(name)->select(only_sealed, SelectionContext{cm, robot, nullptr}).chosen) << name;
  // No frontiers: no scores, no choice.
  for (const std::string& name : selector_names()) {
    const Selection s = make_selector(name)->select({}, SelectionContext{cm, robot, nullptr});
    EXPECT_TRUE(s.scores.empty());
    EXPECT_FALSE(s.chosen);
  }
}

TEST(Selectors, GdaeAndCfeAgainstHandFormulas) {
  // One frontier whose centroid sits in unknown space: the GDAE kernel sums 0 there, so its second
  // term is e^0 = 1.
  Costmap cm(GridGeometry{40, 40, 0.5, {0.0, 0.0}}, Costmap::kNoInformation);
  Frontier f;
  f.cells = {{30, 30}};
  f.centroid = cm.geometry.center({30, 30});
  f.goal_cell = Cell{30, 30};
  f.goal = f.centroid;
  f.path_distance_m = 4.0;
  const Pose2 robot{1.0, 2.0, 0.0};
  const double d = (f.centroid - robot.position()).norm();
  const Selection g = make_selector("gdae")->select({f}, SelectionContext{cm, robot, nullptr});
  EXPECT_NEAR(g.scores[0].h, std::tanh(std::exp(d * d / 25.0) / std::exp(4.0)) * 10.0 + 1.0, 1e-9);
  // CFE: every cell unknown; the disc of 3.5 m = 7 cells around (30,30), clipped to the grid at
  // x, y <= 39, holds cells with dx²+dy² <= 49 and dx, dy <= 9: all of them (the radius is 7).
  int count = 0;
  for (int dy = -7; dy <= 7; ++dy)
    for (int dx = -7; dx <= 7; ++dx) count += dx * dx + dy * dy <= 49 ? 1 : 0;
  const Selection c = make_selector("cfe")->select({f}, SelectionContext{cm, robot, nullptr});
  EXPECT_NEAR(c.scores[0].h, -count * 0.25 * std::exp(-0.5 * 4.0), 1e-12);
}

}  // namespace
}  // namespace fhdrl
