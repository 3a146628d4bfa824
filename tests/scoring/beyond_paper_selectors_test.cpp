// The selectors that go beyond the paper — explore-lite, fh-path, gain, tour — and the pieces they
// are built from (the information-gain ray cast, the open-tour solver), each against values worked
// out by hand on small maps.
#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>
#include <fhdrl/frontier/path_distance.hpp>
#include <fhdrl/scoring/distance_score.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>
#include <fhdrl/scoring/information_gain.hpp>
#include <fhdrl/scoring/occupancy_score.hpp>
#include <fhdrl/scoring/tour.hpp>

#include "scoring/scoring_maps.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace fhdrl {
namespace {

// Free cells 0, occupied 254, unknown 255: no inflation, so 1-cell corridors stay open.
Costmap plain_costmap(const OccupancyGrid& grid) {
  Costmap c(grid.geometry);
  for (int y = 0; y < grid.geometry.height; ++y)
    for (int x = 0; x < grid.geometry.width; ++x)
      c.at({x, y}) = grid.is_unknown({x, y})    ? Costmap::kNoInformation
                     : grid.is_occupied({x, y}) ? Costmap::kLethal
                                                : Costmap::kFreeSpace;
  return c;
}

TEST(ExploreLiteSelector, ItsCostByHandAndItsMinimumSize) {
  // A 3-cell frontier near the robot (top left) and a 6-cell one farther (top right), 0.2 m cells:
  // 3 cells are 0.6 m < min_frontier_size 0.75 m, so explore_lite never picks the near one.
  const OccupancyGrid grid = grid_from_ascii(R"(
    ###???####??????#
    #...............#
    #...............#
    #...............#
    #################
  )",
                                             0.2);
  const Costmap cm = plain_costmap(grid);
  const Pose2 robot{grid.geometry.center({4, 2}).x(), grid.geometry.center({4, 2}).y(), 0.0};
  FrontierDetector det(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  const auto fs = det.detect(grid, cm, robot);
  ASSERT_EQ(fs.size(), 2u);
  const std::size_t small = fs[0].cells.size() == 3 ? 0 : 1;
  const std::size_t large = 1 - small;
  ASSERT_EQ(fs[large].cells.size(), 6u);
  const Selection s = make_selector("explore-lite")->select(fs, SelectionContext{cm, robot, &det.path_distances()});
  EXPECT_EQ(s.scores[small].h, std::numeric_limits<double>::infinity());
  ASSERT_TRUE(s.chosen);
  EXPECT_EQ(*s.chosen, large);
  // 3.0 · (nearest frontier cell from the robot's cell centre, m) · 0.2 − 1.0 · 6 cells · 0.2.
  double nearest = 1e9;
  for (const Cell& c : fs[large].cells) nearest = std::min(nearest, (grid.geometry.center(c) - robot.position()).norm());
  EXPECT_NEAR(s.scores[large].h, 3.0 * nearest * 0.2 - 6 * 0.2, 1e-12);
  // With a lower minimum the near one wins: its cost has the smaller distance.
  HeuristicConfig any_size;
  any_size.explore_lite_min_frontier_size_m = 0.0;
  const Selection t = make_selector("explore-lite", any_size)->select(fs, SelectionContext{cm, robot, &det.path_distances()});
  ASSERT_TRUE(t.chosen);
  EXPECT_EQ(*t.chosen, small);
}

TEST(FhPathSelector, TheFormulaWithThePathDistance) {
  // The wall at x = 3 makes the left frontier's path much longer than its straight line.
  const OccupancyGrid grid = grid_from_ascii(test::kDetourMap, 1.0);
  const Costmap cm = plain_costmap(grid);
  const Pose2 robot{4.5, 5.5, 0.0};
  FrontierDetector det(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  const auto fs = det.detect(grid, cm, robot);
  ASSERT_EQ(fs.size(), 2u);
  const Selection s = make_selector("fh-path")->select(fs, SelectionContext{cm, robot, &det.path_distances()});
  for (std::size_t i = 0; i < fs.size(); ++i) {
    const double D = distance_score(det.path_distances().at(*fs[i].goal_cell), 1.6, 4.9);
    ASSERT_TRUE(s.scores[i].D && s.scores[i].O);
    EXPECT_DOUBLE_EQ(*s.scores[i].D, D);
    EXPECT_DOUBLE_EQ(s.scores[i].h, 0.4 * D + 0.6 * occupancy_score(fs[i], cm));
  }
}

TEST(InformationGain, CountsTheUnknownCellsTheLidarWouldSeeAndNotThoseBehindWalls) {
  // A 3 x 3 unknown block 1 m right of the viewpoint; 0.25 m cells, range 3.5 m. At 360 rays the
  // rays are 2.6 cm apart there, so each of the 9 cells is hit: 9 · 0.0625 m².
  Costmap cm(GridGeometry{40, 40, 0.25, {0.0, 0.0}}, Costmap::kFreeSpace);
  for (int y = 19; y <= 21; ++y)
    for (int x = 24; x <= 26; ++x) cm.at({x, y}) = Costmap::kNoInformation;
  InformationGain gain;
  EXPECT_DOUBLE_EQ(gain.visible_unknown_m2(cm, {20, 20}), 9 * 0.0625);
  // A wall column between them hides the block entirely.
  Costmap walled = cm;
  for (int y = 10; y <= 30; ++y) walled.at({22, y}) = Costmap::kLethal;
  EXPECT_DOUBLE_EQ(gain.visible_unknown_m2(walled, {20, 20}), 0.0);
  // Out of range: with range 0.5 m the block (its near face 1 m away) is not seen.
  InformationGain short_range(InformationGainConfig{0.5, 360});
  EXPECT_DOUBLE_EQ(short_range.visible_unknown_m2(cm, {20, 20}), 0.0);
}

TEST(InformationGain, CacheForgetsOnlyGainsNearWhatChanged) {
  Costmap cm(GridGeometry{200, 40, 0.1, {0.0, 0.0}}, Costmap::kNoInformation);
  InformationGain gain(InformationGainConfig{1.0, 90});
  gain.refresh(cm);
  const double near_before = gain.cached(cm, {20, 20});
  const double far_before = gain.cached(cm, {180, 20});
  EXPECT_EQ(gain.computed(), 2u);
  EXPECT_EQ(gain.cached(cm, {20, 20}), near_before);
  EXPECT_EQ(gain.computed(), 2u);  // a hit
  // Free the cells around (20, 20): the near viewpoint sees less, the far one (16 m away) is untouched.
  for (int y = 15; y <= 25; ++y)
    for (int x = 15; x <= 25; ++x) cm.at({x, y}) = Costmap::kFreeSpace;
  gain.refresh(cm);
  EXPECT_LT(gain.cached(cm, {20, 20}), near_before);
  EXPECT_EQ(gain.computed(), 3u);
  EXPECT_EQ(gain.cached(cm, {180, 20}), far_before);
  EXPECT_EQ(gain.computed(), 3u);
}

TEST(GainSelector, UtilityIsGainDiscountedByPath) {
  // Two goal points in an all-unknown world but their own cells: gains equal by symmetry, so the
  // nearer one wins; then a lethal ring around the near one leaves it nothing to see.
  Costmap cm(GridGeometry{60, 20, 0.25, {0.0, 0.0}}, Costmap::kNoInformation);
  for (int x = 5; x <= 55; ++x) cm.at({x, 10}) = Costmap::kFreeSpace;
  PathDistanceField field;
  const Pose2 robot{cm.geometry.center({20, 10}).x(), cm.geometry.center({20, 10}).y(), 0.0};
  field.compute(cm, robot.position());
  std::vector<Frontier> fs(2);
  const Cell near_cell{14, 10}, far_cell{40, 10};
  for (int i = 0; i < 2; ++i) {
    const Cell c = i == 0 ? near_cell : far_cell;
    fs[i].cells = {c};
    fs[i].centroid = cm.geometry.center(c);
    fs[i].goal_cell = c;
    fs[i].goal = cm.geometry.center(c);
  }
  HeuristicConfig config;
  const Selection s = make_selector("gain", config)->select(fs, SelectionContext{cm, robot, &field});
  ASSERT_TRUE(s.chosen && s.scores[0].gain_m2 && s.scores[1].gain_m2);
  EXPECT_EQ(*s.chosen, 0u);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(s.scores[i].h, -*s.scores[i].gain_m2 * std::exp(-config.gain_lambda * field.at(*fs[i].goal_cell)),
                1e-12);
  Costmap ringed = cm;
  for (int y = 8; y <= 12; ++y)
    for (int x = 12; x <= 16; ++x)
      if (std::max(std::abs(x - 14), std::abs(y - 10)) == 2) ringed.at({x, y}) = Costmap::kLethal;
  ringed.at({16, 10}) = Costmap::kFreeSpace;  // the corridor still leads in
  const Selection r = make_selector("gain")->select(fs, SelectionContext{ringed, robot, &field});
  ASSERT_TRUE(r.chosen);
  EXPECT_EQ(*r.chosen, 1u);
}

// Points on a line: cost = |a − b|; node 0 at the origin.
TourCosts line_costs(const std::vector<double>& xs) {
  TourCosts c(xs.size(), std::vector<double>(xs.size()));
  for (std::size_t i = 0; i < xs.size(); ++i)
    for (std::size_t j = 0; j < xs.size(); ++j) c[i][j] = std::abs(xs[i] - xs[j]);
  return c;
}

TEST(OpenTour, HeldKarpFindsTheHandOptimum) {
  // From 0: the point at -1 first, then 2 and 3: 1 + 3 + 1 = 5 (2, 3, -1 costs 7; nearest first too).
  const TourCosts c = line_costs({0.0, 2.0, -1.0, 3.0});
  const OpenTour t = solve_open_tour(c);
  EXPECT_TRUE(t.exact);
  EXPECT_EQ(t.order, (std::vector<int>{2, 1, 3}));
  EXPECT_DOUBLE_EQ(t.cost, 5.0);
  EXPECT_DOUBLE_EQ(open_tour_cost(c, t.order), 5.0);
}

TEST(OpenTour, LocalSearchSweepsALineAndMatchesHeldKarpOnSmallInstances) {
  // 20 points 1..20 in shuffled order: the optimum sweeps them, cost 20 (no exact solve at 20).
  std::vector<double> xs{0.0};
  for (int k : {7, 3, 19, 1, 12, 20, 5, 9, 14, 2, 17, 8, 11, 4, 16, 6, 13, 18, 10, 15}) xs.push_back(k);
  const OpenTour sweep = solve_open_tour(line_costs(xs), 12);
  EXPECT_FALSE(sweep.exact);
  EXPECT_DOUBLE_EQ(sweep.cost, 20.0);
  // Scattered points in the plane: the exact tour is never worse, the local search close to it.
  std::vector<std::pair<double, double>> pts{{0, 0}, {3, 1}, {-2, 4}, {5, 5}, {1, -3}, {-4, -1}, {6, -2}, {2, 2}, {-1, 6}};
  TourCosts c(pts.size(), std::vector<double>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j)
      c[i][j] = std::hypot(pts[i].first - pts[j].first, pts[i].second - pts[j].second);
  const OpenTour exact = solve_open_tour(c, 12), local = solve_open_tour(c, 0);
  EXPECT_TRUE(exact.exact);
  EXPECT_LE(exact.cost, local.cost + 1e-12);
  EXPECT_LE(local.cost, exact.cost * 1.05);
  // Given the optimum as a warm start, an exact tie keeps it.
  EXPECT_EQ(solve_open_tour(c, 12, exact.order).order, exact.order);
}

// A 1-cell corridor along y = 10 (0.1 m cells) with viewpoints on it, robot at x = 100.
struct Corridor {
  Costmap cm{GridGeometry{220, 21, 0.1, {0.0, 0.0}}, Costmap::kLethal};
  PathDistanceField field;
  Pose2 robot;
  std::vector<Frontier> frontiers;
  Corridor(const std::vector<int>& xs, double yaw) {
    for (int x = 1; x < 219; ++x) cm.at({x, 10}) = Costmap::kFreeSpace;
    robot = {cm.geometry.center({100, 10}).x(), cm.geometry.center({100, 10}).y(), yaw};
    field.compute(cm, robot.position());
    for (int x : xs) {
      Frontier f;
      f.cells = {{x, 10}};
      f.centroid = cm.geometry.center({x, 10});
      f.goal_cell = Cell{x, 10};
      f.goal = f.centroid;
      frontiers.push_back(f);
    }
  }
};

TEST(TourSelector, GoesWhereTheWholeTourIsShortestNotToTheNearest) {
  // A 1.0 m right, B 1.1 m left, D 5.0 m right, facing right (yaw 0). Nearest-first goes A, B, D:
  // 1.0 + 2.1 + 6.1 = 9.2 m. The tour B, A, D is 1.1 + 2.1 + 4.0 = 7.2 m plus a half turn to face
  // left, 0.14 m/rad · π.
  Corridor w({110, 89, 150}, 0.0);
  const SelectionContext ctx{w.cm, w.robot, &w.field};
  const Selection nf = make_selector("nf")->select(w.frontiers, ctx);
  ASSERT_TRUE(nf.chosen);
  EXPECT_EQ(*nf.chosen, 0u);
  const Selection tour = make_selector("tour")->select(w.frontiers, ctx);
  ASSERT_TRUE(tour.chosen);
  EXPECT_EQ(*tour.chosen, 1u);
  // h = the tour starting there, less the part every such tour shares with the best one (its 6.1 m
  // after the first leg): B's h is its first leg, 1.1 m plus the turn.
  EXPECT_NEAR(tour.scores[1].h, 1.1 + 0.14 * M_PI, 1e-9);
  EXPECT_EQ(tour.scores[1].tour_rank, 0);
  EXPECT_EQ(tour.scores[0].tour_rank, 1);
  EXPECT_EQ(tour.scores[2].tour_rank, 2);
  // Starting at A instead, the rest in tour order (B, D): 1.0 + 2.1 + 6.1 = 9.2 m, no turn: h 9.2 − 6.1.
  EXPECT_NEAR(tour.scores[0].h, 9.2 - 6.1, 1e-9);
}

TEST(TourSelector, KeepsItsOrderBetweenEqualToursWhateverTheFrontierOrder) {
  // Two viewpoints 2 m either side, facing up: both tours cost 2 + 4 m plus the same quarter turn.
  Corridor w({80, 120}, M_PI / 2);
  const auto selector = make_selector("tour");
  const Selection first = selector->select(w.frontiers, SelectionContext{w.cm, w.robot, &w.field});
  ASSERT_TRUE(first.chosen);
  const Vec2 chosen = *w.frontiers[*first.chosen].goal;
  std::reverse(w.frontiers.begin(), w.frontiers.end());
  for (int k = 0; k < 3; ++k) {
    const Selection again = selector->select(w.frontiers, SelectionContext{w.cm, w.robot, &w.field});
    ASSERT_TRUE(again.chosen);
    EXPECT_EQ(*w.frontiers[*again.chosen].goal, chosen) << k;
  }
}

}  // namespace
}  // namespace fhdrl
