#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/frontier/frontier_cells.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>
#include <fhdrl/frontier/path_distance.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <string>

namespace fhdrl {
namespace {

// The costmap the tests plan on: free 0, obstacle 254, unknown 255 (no inflation).
Costmap plain_costmap(const OccupancyGrid& grid) {
  Costmap c(grid.geometry);
  for (std::size_t i = 0; i < grid.data.size(); ++i) {
    switch (OccupancyGrid::classify(grid.data[i])) {
      case CellState::Free: c.data[i] = Costmap::kFreeSpace; break;
      case CellState::Occupied: c.data[i] = Costmap::kLethal; break;
      case CellState::Unknown: c.data[i] = Costmap::kNoInformation; break;
    }
  }
  return c;
}

// Independent, obviously-correct reference for Algorithm 1 (4-neighbour unknown test).
std::vector<std::uint8_t> reference_mask(const OccupancyGrid& grid) {
  const GridGeometry& g = grid.geometry;
  std::vector<std::uint8_t> m(g.size(), 0);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      if (!grid.is_free({x, y})) continue;
      const Cell n[4] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
      for (const Cell& c : n)
        if (g.contains(c) && grid.is_unknown(c)) m[g.index({x, y})] = 1;
    }
  return m;
}

// A frontier-cell picture: 'F' for frontier, else the map character.
std::string picture(const OccupancyGrid& grid, const std::vector<std::uint8_t>& mask) {
  std::string ascii = grid_to_ascii(grid);
  std::string out;
  int y = grid.height() - 1, x = 0;
  for (char ch : ascii) {
    if (ch == '\n') {
      out += '\n';
      --y;
      x = 0;
      continue;
    }
    out += mask[grid.geometry.index({x, y})] ? 'F' : ch;
    ++x;
  }
  return out;
}

OccupancyGrid random_grid(Rng& rng, int w, int h) {
  OccupancyGrid grid(GridGeometry{w, h, 0.05, {0.0, 0.0}});
  for (auto& v : grid.data) {
    const double u = rng.uniform();
    // Exercise the boundary values of classify: -1, other negatives, 0, 64 (free), 65, 100 (occupied).
    static const std::int8_t values[] = {-1, -1, -1, -128, 0, 0, 0, 64, 65, 100};
    v = values[static_cast<int>(u * 10.0)];
  }
  return grid;
}

TEST(FrontierCells, HandDrawnMap) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    ??????????
    ?.....#???
    ?.....#???
    ......#...
    ##########
  )");
  std::vector<std::uint8_t> mask;
  detect_frontier_cells(grid, mask);
  // Free cells touching '?' left/right/up/down. (1,2) touches the '?' at its left; (0,1) the '?'
  // above it; (1,1) touches nothing unknown; the right run touches '?' directly above.
  const std::string expected =
      "??????????\n"
      "?FFFFF#???\n"
      "?F....#???\n"
      "F.....#FFF\n"
      "##########\n";
  EXPECT_EQ(picture(grid, mask), expected);
}

TEST(FrontierCells, MapEdgeIsNotAFrontier) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    ....
    ....
  )");
  std::vector<std::uint8_t> mask;
  detect_frontier_cells(grid, mask);
  EXPECT_EQ(std::count(mask.begin(), mask.end(), 1), 0);
}

TEST(FrontierCells, FullScanMatchesReferenceOnRandomGrids) {
  Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 1 + static_cast<int>(rng.uniform_int(40));
    const int h = 1 + static_cast<int>(rng.uniform_int(12));
    const OccupancyGrid grid = random_grid(rng, w, h);
    std::vector<std::uint8_t> mask;
    detect_frontier_cells(grid, mask);
    ASSERT_EQ(mask, reference_mask(grid)) << "trial " << trial << " " << w << "x" << h;
  }
}

TEST(FrontierCells, RegionScanEqualsFullScanInsideAndLeavesTheRestAlone) {
  Rng rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const int w = 5 + static_cast<int>(rng.uniform_int(50));
    const int h = 5 + static_cast<int>(rng.uniform_int(30));
    const OccupancyGrid grid = random_grid(rng, w, h);
    const std::vector<std::uint8_t> full = reference_mask(grid);
    for (int k = 0; k < 20; ++k) {
      // Rectangles may stick out of the grid on any side, or be empty.
      const int x0 = static_cast<int>(rng.uniform_int(w + 6)) - 3;
      const int y0 = static_cast<int>(rng.uniform_int(h + 6)) - 3;
      const CellRect r{x0, y0, x0 + static_cast<int>(rng.uniform_int(w)), y0 + static_cast<int>(rng.uniform_int(h))};
      std::vector<std::uint8_t> mask(grid.geometry.size(), 7);
      detect_frontier_cells(grid, r, mask);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const std::size_t i = grid.geometry.index({x, y});
          if (r.contains({x, y}))
            ASSERT_EQ(mask[i], full[i]) << "cell " << x << "," << y;
          else
            ASSERT_EQ(mask[i], 7) << "cell " << x << "," << y << " outside the region was written";
        }
    }
  }
}

TEST(FrontierCells, IncrementalRescanOfChangedRegionPlusBorderRestoresFullScan) {
  Rng rng(13);
  for (int trial = 0; trial < 30; ++trial) {
    const int w = 5 + static_cast<int>(rng.uniform_int(40));
    const int h = 5 + static_cast<int>(rng.uniform_int(30));
    OccupancyGrid grid = random_grid(rng, w, h);
    std::vector<std::uint8_t> mask;
    detect_frontier_cells(grid, mask);
    const int x0 = static_cast<int>(rng.uniform_int(w));
    const int y0 = static_cast<int>(rng.uniform_int(h));
    const CellRect changed{x0, y0, std::min(w, x0 + 1 + static_cast<int>(rng.uniform_int(8))),
                           std::min(h, y0 + 1 + static_cast<int>(rng.uniform_int(8)))};
    const OccupancyGrid fresh = random_grid(rng, w, h);
    for (int y = changed.y0; y < changed.y1; ++y)
      for (int x = changed.x0; x < changed.x1; ++x) grid.at({x, y}) = fresh.at({x, y});
    detect_frontier_cells(grid, changed.inflated(1), mask);
    ASSERT_EQ(mask, reference_mask(grid)) << "trial " << trial;
  }
}

TEST(FrontierDetector, ClustersAreEightConnectedWithHandComputedGeometry) {
  // Resolution 1 m so centres are x + 0.5, y + 0.5.
  const OccupancyGrid grid = grid_from_ascii(R"(
    ???????
    ....???
    #...#??
    #...#..
    #######
  )",
                                             1.0);
  FrontierDetector det(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  const std::vector<Frontier>& fs = det.cluster(grid);
  // Frontier cells: top free row y=3 x=0..3 (below '?'), (3,2)? no: (3,2) has right neighbour '#'.
  // (3,3) touches (4,3) '?'. Right pair (5,1),(6,1) touch '?' above. The top row and the right pair
  // are not 8-connected, so two frontiers.
  ASSERT_EQ(fs.size(), 2u);
  const Frontier& a = fs[0].cells.size() == 4 ? fs[0] : fs[1];
  const Frontier& b = fs[0].cells.size() == 4 ? fs[1] : fs[0];
  ASSERT_EQ(a.cells.size(), 4u);
  EXPECT_NEAR(a.centroid.x(), (0.5 + 1.5 + 2.5 + 3.5) / 4.0, 1e-12);
  EXPECT_NEAR(a.centroid.y(), 3.5, 1e-12);
  EXPECT_NEAR(a.radius_m, 1.5, 1e-12);
  EXPECT_NEAR(a.length_m, 4.0, 1e-12);
  EXPECT_NEAR(std::abs(a.farthest.x() - 2.0), 1.5, 1e-12);
  ASSERT_EQ(b.cells.size(), 2u);
  EXPECT_NEAR(b.centroid.x(), 6.0, 1e-12);
  EXPECT_NEAR(b.centroid.y(), 1.5, 1e-12);
  EXPECT_NEAR(b.radius_m, 0.5, 1e-12);
}

// Textbook clustering, written for the test: frontier cells by the reference mask, seeds in
// row-major order, breadth-first over the 8 neighbours (rows bottom to top, columns left to right
// within each), each neighbour checked with bounds; the same length and wall-contact filters as
// FrontierConfig documents, with every cell's 5 x 5 neighbourhood checked one cell at a time.
std::vector<Frontier> reference_clusters(const OccupancyGrid& grid, const FrontierConfig& config) {
  const GridGeometry& g = grid.geometry;
  std::vector<std::uint8_t> mask = reference_mask(grid);
  std::vector<Frontier> out;
  for (int y0 = 0; y0 < g.height; ++y0)
    for (int x0 = 0; x0 < g.width; ++x0) {
      if (mask[g.index({x0, y0})] != 1) continue;
      std::vector<Cell> cells{{x0, y0}};
      mask[g.index({x0, y0})] = 2;
      for (std::size_t head = 0; head < cells.size(); ++head)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Cell n{cells[head].x + dx, cells[head].y + dy};
            if (g.contains(n) && mask[g.index(n)] == 1) {
              mask[g.index(n)] = 2;
              cells.push_back(n);
            }
          }
      const double length = static_cast<double>(cells.size()) * g.resolution;
      if (length < config.min_size_m) continue;
      std::size_t touching = 0;
      for (const Cell& c : cells) {
        bool touch = false;
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx)
            {
            const Cell n{c.x + dx, c.y + dy};
            touch = touch || (g.contains(n) && grid.is_occupied(n));
          }
        touching += touch ? 1 : 0;
      }
      const double fraction = static_cast<double>(touching) / static_cast<double>(cells.size());
      const double open = static_cast<double>(cells.size() - touching) * g.resolution;
      if (config.max_wall_contact_fraction < 1.0 && fraction > config.max_wall_contact_fraction &&
          open < std::max(config.min_size_m - 4.0 * g.resolution, g.resolution) - 1e-9)
        continue;
      Frontier f;
      f.cells = cells;
      f.length_m = length;
      out.push_back(f);
    }
  return out;
}

TEST(FrontierDetector, ClusteringEqualsATextbookBreadthFirstSearch) {
  // Random grids, many with large free areas so that clusters are long, and edge rows and columns
  // everywhere: the detector's cells must come out in the same clusters, in the same order.
  Rng rng(29);
  for (int trial = 0; trial < 60; ++trial) {
    const int w = 1 + static_cast<int>(rng.uniform_int(trial < 30 ? 20 : 90));
    const int h = 1 + static_cast<int>(rng.uniform_int(trial < 30 ? 20 : 70));
    OccupancyGrid grid = random_grid(rng, w, h);
    if (trial % 2 == 1)  // mostly free with sparse unknown and occupied specks: long, branching frontiers
      for (auto& v : grid.data) {
        const double u = rng.uniform();
        v = u < 0.08 ? OccupancyGrid::kUnknown : (u < 0.12 ? OccupancyGrid::kOccupied : OccupancyGrid::kFree);
      }
    const FrontierConfig config{trial % 3 == 0 ? 0.0 : 0.15, 1.5, 0.5, trial % 4 == 0 ? 1.0 : 0.5};
    const std::vector<Frontier> want = reference_clusters(grid, config);
    FrontierDetector det(config);
    const std::vector<Frontier>& got = det.cluster(grid);
    ASSERT_EQ(got.size(), want.size()) << "trial " << trial << " " << w << "x" << h;
    for (std::size_t k = 0; k < want.size(); ++k) {
      ASSERT_EQ(got[k].cells.size(), want[k].cells.size()) << "trial " << trial << " cluster " << k;
      for (std::size_t j = 0; j < want[k].cells.size(); ++j)
        ASSERT_EQ(got[k].cells[j], want[k].cells[j]) << "trial " << trial << " cluster " << k << " cell " << j;
      EXPECT_DOUBLE_EQ(got[k].length_m, want[k].length_m);
    }
  }
}

TEST(FrontierDetector, DiagonalNeighboursJoinOneCluster) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    #?###
    #.?##
    ##.?#
    ###.?
    #####
  )",
                                             1.0);
  FrontierDetector det(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  const auto& fs = det.cluster(grid);
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_EQ(fs[0].cells.size(), 3u);
}

TEST(FrontierDetector, MinSizeFiltersOnLength) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    ?????#??
    .....#..
    ########
  )");  // 0.05 m cells: a 5-cell (0.25 m) and a 2-cell (0.10 m) frontier
  FrontierDetector det(FrontierConfig{0.2, 1.5, 0.5, 1.0});
  EXPECT_EQ(det.cluster(grid).size(), 1u);
  det.set_config(FrontierConfig{0.05, 1.5, 0.5, 1.0});
  EXPECT_EQ(det.cluster(grid).size(), 2u);
  det.set_config(FrontierConfig{0.3, 1.5, 0.5, 1.0});
  EXPECT_EQ(det.cluster(grid).size(), 0u);
}

TEST(FrontierDetector, APassageFrontierShorterThanMinSizeIsKeptWhenAsked) {
  // A corridor 6 cells wide (0.30 m at 0.05 m) runs up into the unknown: its frontier is the row of
  // 6 free cells below the '?' row, with a wall at each end. The open frontier on the right (6
  // cells, no wall at its right end) is not a passage.
  const OccupancyGrid grid = grid_from_ascii(R"(
    #??????#??????
    #......#......
    #......#......
    ##############
  )");
  FrontierConfig config{0.5, 1.5, 0.5, 1.0};  // min size 0.5 m: both 0.30 m frontiers dropped
  FrontierDetector det(config);
  EXPECT_EQ(det.cluster(grid).size(), 0u);
  config.min_passage_m = 0.25;
  det.set_config(config);
  const auto& kept = det.cluster(grid);
  ASSERT_EQ(kept.size(), 1u) << "only the frontier with a wall at both ends";
  EXPECT_EQ(kept[0].cells.size(), 6u);
  EXPECT_NEAR(kept[0].centroid.x(), 0.05 * 4.0, 1e-9) << "cells x = 1..6, centres 0.075..0.325";
  config.min_passage_m = 0.35;  // longer than the passage's 0.30 m
  det.set_config(config);
  EXPECT_EQ(det.cluster(grid).size(), 0u);
  config.min_passage_m = -1.0;
  EXPECT_THROW(det.set_config(config), ParameterError);
}

TEST(FrontierDetector, GoalIsNearestReachableCellAndUnreachableFrontiersStayListed) {
  // Left room holds the robot; the right room is sealed off by a wall, so its frontier has no goal.
  const OccupancyGrid grid = grid_from_ascii(R"(
    ???????#????
    .......#....
    .......#....
    .......#....
    ############
  )",
                                             1.0);
  const Costmap cm = plain_costmap(grid);
  FrontierDetector det(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  const auto fs = det.detect(grid, cm, Pose2{0.5, 1.5, 0.0});
  ASSERT_EQ(fs.size(), 2u);
  const Frontier& left = fs[0].centroid.x() < 7.0 ? fs[0] : fs[1];
  const Frontier& right = fs[0].centroid.x() < 7.0 ? fs[1] : fs[0];
  ASSERT_TRUE(left.goal.has_value());
  EXPECT_TRUE(left.reachable());
  // Centroid (3.5, 3.5) is a frontier cell itself, free and reachable: it is the goal.
  EXPECT_EQ(*left.goal_cell, (Cell{3, 3}));
  // Robot (0,1) -> (3,3): two diagonal steps and one straight step.
  EXPECT_NEAR(left.path_distance_m, 2.0 * std::sqrt(2.0) + 1.0, 1e-9);
  EXPECT_FALSE(right.goal.has_value());
  EXPECT_FALSE(right.reachable());
  EXPECT_TRUE(std::isinf(right.path_distance_m));
}

TEST(FrontierDetector, GoalFallsBackToFrontierCellsBeyondSearchRadius) {
  // An L-shaped frontier whose centroid lies in unknown space more than the search radius from any
  // free cell.
  const OccupancyGrid grid = grid_from_ascii(R"(
    ??????????.
    ??????????.
    ??????????.
    ??????????.
    ??????????.
    ...........
  )",
                                             1.0);
  FrontierDetector det(FrontierConfig{0.0, 0.5, 0.5, 1.0});
  const auto fs = det.detect(grid, plain_costmap(grid), Pose2{0.5, 0.5, 0.0});
  ASSERT_EQ(fs.size(), 1u);
  ASSERT_TRUE(fs[0].goal_cell.has_value());
  const Cell g = *fs[0].goal_cell;
  EXPECT_TRUE(grid.is_free(g));
  // Whatever cell was picked, no reachable frontier cell is nearer the centroid.
  const double dg = (grid.geometry.center(g) - fs[0].centroid).norm();
  for (const Cell& c : fs[0].cells) EXPECT_LE(dg, (grid.geometry.center(c) - fs[0].centroid).norm() + 1e-12);
}

TEST(PathDistanceField, StraightDiagonalAndDetour) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    .....
    .###.
    .....
  )",
                                             0.5);
  PathDistanceField pd;
  const auto start = pd.compute(plain_costmap(grid), {0.25, 0.25});
  ASSERT_TRUE(start.has_value());
  EXPECT_EQ(*start, (Cell{0, 0}));
  EXPECT_DOUBLE_EQ(pd.at({0, 0}), 0.0);
  EXPECT_NEAR(pd.at({4, 0}), 4 * 0.5, 1e-12);
  // To (2,2) over the wall: along the bottom to (1,0)... (0,0)->(0,1)->(1,2) cannot cut (1,1)'s
  // corner, so (0,1)->(0,2)->(1,2)->(2,2): 4 straight steps.
  EXPECT_NEAR(pd.at({2, 2}), 4 * 0.5, 1e-12);
  EXPECT_TRUE(std::isinf(pd.at({2, 1})));  // obstacle
  EXPECT_TRUE(std::isinf(pd.at({9, 9})));  // off the grid
}

TEST(PathDistanceField, OpenDiagonalCostsRootTwo) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    ....
    ....
    ....
    ....
  )",
                                             0.1);
  PathDistanceField pd;
  pd.compute(plain_costmap(grid), {0.05, 0.05});
  EXPECT_NEAR(pd.at({3, 3}), 3 * std::sqrt(2.0) * 0.1, 1e-12);
  EXPECT_NEAR(pd.at({3, 1}), (std::sqrt(2.0) + 2.0) * 0.1, 1e-12);
}

TEST(PathDistanceField, InscribedStartUsesNearestTraversableCell) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    .....
    .....
    .....
  )",
                                             1.0);
  Costmap cm = plain_costmap(grid);
  cm.at({0, 0}) = Costmap::kInscribed;
  PathDistanceField pd;
  auto start = pd.compute(cm, {0.5, 0.5}, 1.2);
  ASSERT_TRUE(start.has_value());
  EXPECT_TRUE(*start == (Cell{1, 0}) || *start == (Cell{0, 1}));
  EXPECT_DOUBLE_EQ(pd.at(*start), 1.0);  // seeded with the straight-line offset
  EXPECT_TRUE(std::isinf(pd.at({0, 0})));
  // With a radius too small to reach any neighbour centre nothing is reachable.
  start = pd.compute(cm, {0.5, 0.5}, 0.5);
  EXPECT_FALSE(start.has_value());
  EXPECT_TRUE(std::isinf(pd.at({4, 2})));
}

// The field's labels against a textbook heap Dijkstra written here (a different algorithm with the
// same arithmetic: each label is the previous one plus one step, in double). Random costmaps with
// every cost class, including inscribed and unknown cells, and a seed inside an inscribed cell.
std::vector<double> heap_dijkstra(const Costmap& cm, Cell seed, double seed_dist) {
  const GridGeometry& g = cm.geometry;
  std::vector<double> d(g.size(), PathDistanceField::kUnreachable);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  d[g.index(seed)] = seed_dist;
  open.push({seed_dist, g.index(seed)});
  const auto ok = [&](int x, int y) { return g.contains(Cell{x, y}) && Costmap::traversable(cm.at(Cell{x, y})); };
  while (!open.empty()) {
    const auto [dist, i] = open.top();
    open.pop();
    if (dist > d[i]) continue;
    const Cell c = g.cell(i);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !ok(c.x + dx, c.y + dy)) continue;
        if (dx != 0 && dy != 0 && (!ok(c.x + dx, c.y) || !ok(c.x, c.y + dy))) continue;
        const double step = (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * g.resolution;
        const std::size_t j = g.index({c.x + dx, c.y + dy});
        if (dist + step < d[j]) {
          d[j] = dist + step;
          open.push({d[j], j});
        }
      }
  }
  return d;
}

TEST(PathDistanceField, EqualsAHeapDijkstraBitForBit) {
  Rng rng(7);
  PathDistanceField pd;
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 20 + static_cast<int>(rng.uniform_int(60)), h = 20 + static_cast<int>(rng.uniform_int(60));
    const double res = trial % 2 == 0 ? 0.05 : 0.032;
    Costmap cm(GridGeometry{w, h, res, {-1.0, 2.0}});
    const std::uint8_t classes[] = {0, 0, 0, 0, 17, 120, 252, Costmap::kInscribed, Costmap::kLethal,
                                    Costmap::kNoInformation};
    for (auto& v : cm.data) v = classes[rng.uniform_int(10)];
    const Cell s{static_cast<int>(rng.uniform_int(w)), static_cast<int>(rng.uniform_int(h))};
    cm.at(s) = trial % 3 == 0 ? Costmap::kInscribed : 0;
    const auto seed = pd.compute(cm, cm.geometry.center(s), 3 * res);
    if (!seed) {
      for (std::size_t i = 0; i < cm.data.size(); ++i) EXPECT_TRUE(std::isinf(pd.at(cm.geometry.cell(i))));
      continue;
    }
    const double seed_dist = *seed == s ? 0.0 : (cm.geometry.center(*seed) - cm.geometry.center(s)).norm();
    const std::vector<double> want = heap_dijkstra(cm, *seed, seed_dist);
    for (std::size_t i = 0; i < cm.data.size(); ++i) ASSERT_EQ(pd.at(cm.geometry.cell(i)), want[i]) << trial << " " << i;
    // Bounded to a few targets: exact for those.
    std::vector<Cell> targets;
    for (int k = 0; k < 4; ++k)
      targets.push_back({static_cast<int>(rng.uniform_int(w)), static_cast<int>(rng.uniform_int(h))});
    pd.compute_until(cm, cm.geometry.center(s), targets, 3 * res);
    for (const Cell& t : targets) {
      if (Costmap::traversable(cm.at(t))) {
        EXPECT_EQ(pd.at(t), want[cm.geometry.index(t)]) << trial;
      }
    }
  }
}

TEST(FrontierConfig, ValidateNamesTheField) {
  FrontierConfig c;
  EXPECT_NO_THROW(c.validate());
  c.goal_search_radius_m = -1.0;
  try {
    c.validate();
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("goal_search_radius_m"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos);
  }
  c = FrontierConfig{};
  c.min_size_m = std::nan("");
  EXPECT_THROW(c.validate(), ParameterError);
}

}  // namespace
}  // namespace fhdrl

namespace fhdrl {
namespace {

TEST(FrontierDetector, WallSeamsAreDroppedRealFrontiersKept) {
  // Row 4 (from the top) is a wall face where grazing rays cleared runs of cells, exposing the
  // wall's unknown inside: those frontier cells are all near the wall. The column on the right is
  // a real frontier into unknown space that comes near a wall only at its ends.
  const OccupancyGrid grid = grid_from_ascii(R"(
    #######################?
    #......................?
    #......................?
    #......................?
    #......................?
    #......................?
    #......................?
    #......................?
    #......................?
    #......................?
    #......................?
    #..#...#..#...#..#...#.?
    ??????????????????????#?
    #######################?
  )");
  FrontierDetector pure(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  const auto& all = pure.cluster(grid);
  std::size_t seam_cells = 0;
  for (const Frontier& f : all)
    for (const Cell& c : f.cells) seam_cells += c.y == 2 && c.x < 22;
  EXPECT_EQ(seam_cells, 15u) << "Algorithm 1 alone reports every cleared cell of the face";
  FrontierDetector filtered(FrontierConfig{0.0, 1.5, 0.5, 0.5});
  const auto& fs = filtered.cluster(grid);
  ASSERT_EQ(fs.size(), 1u);
  for (const Cell& c : fs[0].cells) EXPECT_EQ(c.x, 22) << "only the open column on the right remains";
  EXPECT_EQ(fs[0].cells.size(), 11u);
}

TEST(FrontierDetector, AFrontierJoinedByAWallFaceRunIsKept) {
  // A corridor seen from its far end: the frontier across its open end (the top row) has joined the
  // run of the right wall's face that grazing rays cleared (the column next to the '?' column).
  // Most of the 35 cells lie within two cells of a wall, but the 14 away from any wall (0.70 m at
  // 5 cm) are as long as the open part of a frontier of the minimum size between two walls: less
  // the two touching cells at each end, 0.50 m - 0.20 m here.
  const OccupancyGrid grid = grid_from_ascii(R"(
    ??????????????????????
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    #.................?###
    ######################
  )");
  FrontierDetector pure(FrontierConfig{0.5, 1.5, 0.5, 1.0});
  ASSERT_EQ(pure.cluster(grid).size(), 1u);
  ASSERT_EQ(pure.cluster(grid)[0].cells.size(), 35u) << "17 across the top, 18 more down the face";
  FrontierDetector kept(FrontierConfig{0.5, 1.5, 0.5, 0.5});
  ASSERT_EQ(kept.cluster(grid).size(), 1u) << "21 of 35 cells touch a wall, but 14 do not";
  // With a minimum size whose open part exceeds those 14 cells' 0.70 m (0.95 m - 0.20 m), the
  // cluster is a wall's inside again.
  FrontierDetector strict(FrontierConfig{0.95, 1.5, 0.5, 0.5});
  EXPECT_TRUE(strict.cluster(grid).empty());
}

TEST(FrontierDetector, RingFrontierGoalIsNotAtItsCentroid) {
  // A robot in an open area sees a disc: the frontier is a ring whose centroid is the robot's own
  // cell. The goal must lie near the ring, not at the robot.
  const int n = 41;
  const double res = 0.1;
  OccupancyGrid grid(GridGeometry{n, n, res, {0.0, 0.0}});
  const Vec2 centre(n * res / 2, n * res / 2);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if ((grid.geometry.center({x, y}) - centre).norm() < 1.6) grid.at({x, y}) = OccupancyGrid::kFree;
  Costmap costmap(grid.geometry, Costmap::kFreeSpace);
  for (std::size_t i = 0; i < grid.data.size(); ++i)
    if (grid.data[i] < 0) costmap.data[i] = Costmap::kNoInformation;
  FrontierDetector det(FrontierConfig{0.0, 1.5, 0.5, 1.0});
  const auto fs = det.detect(grid, costmap, {centre.x(), centre.y(), 0.0});
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_LT((fs[0].centroid - centre).norm(), 0.1) << "the centroid is the robot's position";
  ASSERT_TRUE(fs[0].goal);
  EXPECT_GT((*fs[0].goal - centre).norm(), 1.2) << "the goal is out at the ring";
}

}  // namespace
}  // namespace fhdrl

namespace fhdrl {
namespace {

TEST(FrontierDetector, GoalMustSeeItsFrontierNotHideBehindAWall) {
  // The robot's corridor (bottom) is reachable; the frontier (top, next to unknown) lies just behind
  // a wall, in a strip the map does not yet connect to the robot. The nearest reachable cell is
  // across the wall, where the frontier can never be seen from: no goal is better than that one.
  const OccupancyGrid grid = grid_from_ascii(R"(
    ????????????????????????????????????????
    ........................................
    ........................................
    ########################################
    ........................................
    ........................................
    ........................................
  )",
                                             0.1);
  Costmap costmap(grid.geometry, Costmap::kFreeSpace);
  for (std::size_t i = 0; i < grid.data.size(); ++i) {
    if (grid.data[i] < 0) costmap.data[i] = Costmap::kNoInformation;
    if (grid.data[i] == OccupancyGrid::kOccupied) costmap.data[i] = Costmap::kLethal;
  }
  FrontierDetector det(FrontierConfig{0.0, 1.0, 0.5, 1.0});
  const auto fs = det.detect(grid, costmap, {0.5, 0.2, 0.0});
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_FALSE(fs[0].goal) << "goal at (" << (fs[0].goal ? fs[0].goal->x() : 0) << ", "
                           << (fs[0].goal ? fs[0].goal->y() : 0) << ") is behind the wall";
  EXPECT_FALSE(fs[0].reachable());
}

}  // namespace
}  // namespace fhdrl
