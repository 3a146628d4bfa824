#include <fhdrl/core/error.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/planning/astar.hpp>
#include <fhdrl/planning/path_utils.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace fhdrl {
namespace {

const double kSqrt2 = std::sqrt(2.0);

// The cost term alone, without the tight band's extra charge (the tests of the band are below).
PlannerConfig cost_only() {
  PlannerConfig c;
  c.turn_band_weight = 0.0;
  return c;
}

// '.' free, '#' lethal, 'I' inscribed, '?' unknown, 'h' 252 (most expensive passable), 'm' 126.
// First row is the top (largest y), as grid_from_ascii draws it.
Costmap costmap_from_rows(const std::vector<std::string>& rows, double res = 0.1) {
  GridGeometry g{static_cast<int>(rows.front().size()), static_cast<int>(rows.size()), res, {0.0, 0.0}};
  Costmap cm(g, Costmap::kFreeSpace);
  for (int r = 0; r < g.height; ++r) {
    for (int x = 0; x < g.width; ++x) {
      std::uint8_t v = 0;
      switch (rows[r][x]) {
        case '#': v = Costmap::kLethal; break;
        case 'I': v = Costmap::kInscribed; break;
        case '?': v = Costmap::kNoInformation; break;
        case 'h': v = 252; break;
        case 'm': v = 126; break;
        default: v = 0;
      }
      cm.at({x, g.height - 1 - r}) = v;
    }
  }
  return cm;
}

// Checks 8-connectivity and that no diagonal step squeezes between two cells it may not enter.
void expect_valid_cells(const PlanResult& r, const Costmap& cm, bool allow_inscribed_prefix = false) {
  ASSERT_FALSE(r.cells.empty());
  bool in_prefix = allow_inscribed_prefix;
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    const Cell c = r.cells[i];
    ASSERT_TRUE(cm.geometry.contains(c));
    const std::uint8_t v = cm.at(c);
    EXPECT_NE(v, Costmap::kLethal) << "cell " << c.x << "," << c.y;
    const bool prev_in_prefix = in_prefix;
    if (v < Costmap::kInscribed) in_prefix = false;
    if (!in_prefix) {
      EXPECT_LT(v, Costmap::kInscribed) << "cell " << c.x << "," << c.y;
    }
    if (i == 0) continue;
    const Cell p = r.cells[i - 1];
    const int dx = c.x - p.x, dy = c.y - p.y;
    ASSERT_LE(std::abs(dx), 1);
    ASSERT_LE(std::abs(dy), 1);
    ASSERT_FALSE(dx == 0 && dy == 0);
    if (dx != 0 && dy != 0 && !prev_in_prefix) {
      EXPECT_LT(cm.at({p.x + dx, p.y}), Costmap::kInscribed);
      EXPECT_LT(cm.at({p.x, p.y + dy}), Costmap::kInscribed);
    }
  }
}

TEST(AStar, OpenGridCostIsOctileDistance) {
  const Costmap cm(GridGeometry{10, 10, 0.1, {0.0, 0.0}}, Costmap::kFreeSpace);
  AStarPlanner planner;
  const PlanResult r = planner.plan(cm, Cell{0, 0}, Cell{9, 4});
  ASSERT_EQ(r.status, PlanResult::Status::Ok);
  EXPECT_NEAR(r.cost, (5.0 + 4.0 * kSqrt2) * 0.1, 1e-9);
  EXPECT_NEAR(r.length_m, (5.0 + 4.0 * kSqrt2) * 0.1, 1e-9);
  EXPECT_EQ(r.cells.front(), (Cell{0, 0}));
  EXPECT_EQ(r.cells.back(), (Cell{9, 4}));
  EXPECT_EQ(r.cells.size(), 10u);  // 9 moves: max(dx, dy)
  ASSERT_EQ(r.path.size(), r.cells.size());
  EXPECT_NEAR(r.path.front().x(), 0.05, 1e-12);
  expect_valid_cells(r, cm);
}

TEST(AStar, WallForcesDetourOverItsEnd) {
  const Costmap cm = costmap_from_rows({
      ".......",
      "...#...",
      "...#...",
      "...#...",
      "...#...",
  });
  AStarPlanner planner;
  const PlanResult r = planner.plan(cm, Cell{1, 0}, Cell{5, 0});
  ASSERT_EQ(r.status, PlanResult::Status::Ok);
  // (1,0)->(2,4): 3 + sqrt2; (2,4)->(4,4): 2 (the diagonal onto (3,4) would cut the wall's corner);
  // (4,4)->(5,0): 3 + sqrt2.
  EXPECT_NEAR(r.cost, (8.0 + 2.0 * kSqrt2) * 0.1, 1e-9);
  expect_valid_cells(r, cm);
}

TEST(AStar, AvoidsCostBandWhenDetourIsCheaper) {
  // Band rows y=2..4 cost 252 except the free gap at x=10. With w=3 crossing the band straight costs
  // 8 + 3*3 = 17 cells; the detour through the gap costs (2sqrt2+3) + 2 + (4sqrt2+1) = 6sqrt2+6 = 14.49.
  const Costmap cm = costmap_from_rows({
      "...........",
      "...........",
      "...........",
      "...........",
      "hhhhhhhhhh.",
      "hhhhhhhhhh.",
      "hhhhhhhhhh.",
      "...........",
      "...........",
  });
  AStarPlanner planner(cost_only());
  const PlanResult r = planner.plan(cm, Cell{5, 0}, Cell{5, 8});
  ASSERT_EQ(r.status, PlanResult::Status::Ok);
  EXPECT_NEAR(r.cost, (6.0 * kSqrt2 + 6.0) * 0.1, 1e-9);
  for (const Cell& c : r.cells) EXPECT_EQ(cm.at(c), 0) << c.x << "," << c.y;
  expect_valid_cells(r, cm);

  // Without the cost term the straight 8-cell crossing wins.
  PlannerConfig geometric_config = cost_only();
  geometric_config.cost_weight = 0.0;
  AStarPlanner geometric(geometric_config);
  const PlanResult g = geometric.plan(cm, Cell{5, 0}, Cell{5, 8});
  EXPECT_NEAR(g.cost, 0.8, 1e-9);
}

TEST(AStar, CrossesCostBandWhenDetourIsTooLong) {
  // The gap is now at x=30: the detour costs 6sqrt2 + 46 = 54.5 cells, crossing costs 17.
  std::vector<std::string> rows(9, std::string(31, '.'));
  for (int r = 4; r <= 6; ++r) rows[r] = std::string(30, 'h') + ".";
  const Costmap cm = costmap_from_rows(rows);
  AStarPlanner planner(cost_only());
  const PlanResult r = planner.plan(cm, Cell{5, 0}, Cell{5, 8});
  ASSERT_EQ(r.status, PlanResult::Status::Ok);
  EXPECT_NEAR(r.cost, 17.0 * 0.1, 1e-9);
  EXPECT_NEAR(r.length_m, 0.8, 1e-9);
  expect_valid_cells(r, cm);
}

TEST(AStar, NeverEntersLethalOrInscribedAndReportsNoPath) {
  const Costmap cm = costmap_from_rows({
      ".....",
      ".III.",
      ".I.#.",
      ".III.",
      ".....",
  });
  AStarPlanner planner;
  EXPECT_EQ(planner.plan(cm, Cell{0, 0}, Cell{2, 2}).status, PlanResult::Status::NoPath);
  const PlanResult r = planner.plan(cm, Cell{0, 2}, Cell{4, 2});
  ASSERT_EQ(r.status, PlanResult::Status::Ok);
  expect_valid_cells(r, cm);
  // Around the ring's outside: every diagonal past its corners would cut an inscribed cell, so the
  // route is 8 orthogonal steps: up 2, across 4, down 2.
  EXPECT_NEAR(r.cost, 0.8, 1e-9);
}

TEST(AStar, BlockedStartAndGoalStatuses) {
  const Costmap cm = costmap_from_rows({
      "..?",
      ".#I",
      "...",
  });
  AStarPlanner planner;
  EXPECT_EQ(planner.plan(cm, Cell{1, 1}, Cell{0, 0}).status, PlanResult::Status::StartBlocked);
  EXPECT_EQ(planner.plan(cm, Cell{-1, 0}, Cell{0, 0}).status, PlanResult::Status::StartBlocked);
  EXPECT_EQ(planner.plan(cm, Cell{0, 0}, Cell{1, 1}).status, PlanResult::Status::GoalBlocked);
  EXPECT_EQ(planner.plan(cm, Cell{0, 0}, Cell{2, 1}).status, PlanResult::Status::GoalBlocked);
  EXPECT_EQ(planner.plan(cm, Cell{0, 0}, Cell{2, 2}).status, PlanResult::Status::GoalBlocked);
  EXPECT_EQ(planner.plan(cm, Cell{0, 0}, Cell{3, 0}).status, PlanResult::Status::GoalBlocked);
  const PlanResult same = planner.plan(cm, Cell{0, 0}, Cell{0, 0});
  EXPECT_EQ(same.status, PlanResult::Status::Ok);
  EXPECT_EQ(same.cells.size(), 1u);
  EXPECT_EQ(same.cost, 0.0);
}

TEST(AStar, AllowUnknownPlansThroughUnknownAtItsCost) {
  const Costmap cm = costmap_from_rows({
      "...",
      "???",
      "...",
  });
  AStarPlanner strict;
  EXPECT_EQ(strict.plan(cm, Cell{1, 0}, Cell{1, 2}).status, PlanResult::Status::NoPath);
  PlannerConfig cfg;
  cfg.allow_unknown = true;
  cfg.unknown_cost = 126.0;
  AStarPlanner lenient(cfg);
  const PlanResult r = lenient.plan(cm, Cell{1, 0}, Cell{1, 2});
  ASSERT_EQ(r.status, PlanResult::Status::Ok);
  // One step onto unknown (1 + 3 * 126/252 = 2.5) and one onto free (1).
  EXPECT_NEAR(r.cost, 3.5 * 0.1, 1e-9);
}

TEST(AStar, NoDiagonalCornerCutting) {
  const Costmap pinched = costmap_from_rows({
      "#.",
      ".#",
  });
  AStarPlanner planner;
  EXPECT_EQ(planner.plan(pinched, Cell{0, 0}, Cell{1, 1}).status, PlanResult::Status::NoPath);
  const Costmap half = costmap_from_rows({
      "..",
      ".#",
  });
  const PlanResult r = planner.plan(half, Cell{0, 0}, Cell{1, 1});
  ASSERT_EQ(r.status, PlanResult::Status::Ok);
  EXPECT_NEAR(r.cost, 0.2, 1e-9);  // two orthogonal steps, not one diagonal
  EXPECT_EQ(r.cells.size(), 3u);
}

TEST(AStar, StartInInscribedBandMayLeaveButNotReenter) {
  // The robot stands at (1,1) in the inscribed band next to the wall; the band on the right (x=4)
  // is a separate inscribed strip it may not cross, so the route goes around it.
  const Costmap cm = costmap_from_rows({
      "......",
      "#I..I.",
      "#I..I.",
      "#I..I.",
      "#I..I.",
  });
  AStarPlanner planner;
  const PlanResult r = planner.plan(cm, Cell{1, 1}, Cell{5, 1});
  ASSERT_EQ(r.status, PlanResult::Status::Ok);
  expect_valid_cells(r, cm, /*allow_inscribed_prefix=*/true);
  EXPECT_EQ(cm.at(r.cells.front()), Costmap::kInscribed);

  // Walled in by lethal cells except through other inscribed cells of its own band: still allowed out.
  const Costmap pocket = costmap_from_rows({
      "....",
      "#I#.",
      "#I#.",
      "###.",
  });
  const PlanResult out = planner.plan(pocket, Cell{1, 1}, Cell{3, 0});
  ASSERT_EQ(out.status, PlanResult::Status::Ok);
  EXPECT_EQ(out.cells[1], (Cell{1, 2}));
}

TEST(AStar, WorldOverloadPutsExactEndpoints) {
  const Costmap cm(GridGeometry{20, 10, 0.05, {-0.5, -0.25}}, Costmap::kFreeSpace);
  AStarPlanner planner;
  const Vec2 start(-0.43, -0.2), goal(0.41, 0.17);
  const PlanResult r = planner.plan(cm, start, goal);
  ASSERT_EQ(r.status, PlanResult::Status::Ok);
  EXPECT_EQ(r.path.front(), start);
  EXPECT_EQ(r.path.back(), goal);
  EXPECT_NEAR(r.length_m, path_length(r.path), 1e-12);
  EXPECT_EQ(r.cells.front(), cm.geometry.cell_of(start));
}

// Independent check of optimality: plain Bellman-Ford relaxation with the same step rule.
// `band` is the lowest cost charged `band_w` more per unit of length (the tight band).
double reference_cost(const Costmap& cm, Cell s, Cell t, double w, int band = 256, double band_w = 0.0) {
  const GridGeometry& g = cm.geometry;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(g.size(), inf);
  d[g.index(s)] = 0.0;
  auto ok = [&](Cell c) { return g.contains(c) && cm.at(c) < 253; };
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const double dc = d[g.index({x, y})];
        if (dc == inf) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            const Cell n{x + dx, y + dy};
            if (!ok(n)) continue;
            if (dx != 0 && dy != 0 && (!ok({x + dx, y}) || !ok({x, y + dy}))) continue;
            const double len = (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * g.resolution;
            const double nd = dc + len * (1.0 + w * cm.at(n) / 252.0 + (cm.at(n) >= band ? band_w : 0.0));
            if (nd < d[g.index(n)] - 1e-12) {
              d[g.index(n)] = nd;
              changed = true;
            }
          }
      }
  }
  return d[g.index(t)];
}

TEST(AStar, MatchesBruteForceOnRandomMapsAndReusesBuffers) {
  Rng rng(42);
  AStarPlanner planner;  // one planner for every map: buffers and stamps are reused
  // The default tight band at 0.1 m cells: the cost at 0.26 m with Nav2's defaults here, by hand
  // floor(252 * exp(-3 * (0.26 - 0.21))) = floor(216.9) = 216, charged 3 more per unit of length.
  const int band = 216;
  ASSERT_EQ(CostmapInflater::cost_at_distance(2.6, 0.1, InflationConfig{}), band);
  const std::uint8_t values[] = {0, 0, 0, 0, 40, 120, 200, 252, 253, 254};
  int solved = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int w = 8 + static_cast<int>(rng.uniform_int(10));
    const int h = 8 + static_cast<int>(rng.uniform_int(10));
    Costmap cm(GridGeometry{w, h, 0.1, {0.0, 0.0}}, 0);
    for (auto& v : cm.data) v = values[rng.uniform_int(10)];
    const Cell s{0, 0}, t{w - 1, h - 1};
    cm.at(s) = 0;
    cm.at(t) = 0;
    const double ref = reference_cost(cm, s, t, 3.0, band, 3.0);
    const PlanResult r = planner.plan(cm, s, t);
    if (std::isinf(ref)) {
      EXPECT_EQ(r.status, PlanResult::Status::NoPath) << "trial " << trial;
      continue;
    }
    ++solved;
    ASSERT_EQ(r.status, PlanResult::Status::Ok) << "trial " << trial;
    EXPECT_NEAR(r.cost, ref, 1e-9) << "trial " << trial;
    expect_valid_cells(r, cm);
  }
  EXPECT_GT(solved, 5);
}

TEST(AStar, ConfigValidationNamesField) {
  PlannerConfig cfg;
  cfg.cost_weight = -1.0;
  try {
    AStarPlanner p(cfg);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "PlannerConfig.cost_weight");
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos);
  }
  cfg = {};
  cfg.unknown_cost = 300.0;
  EXPECT_THROW(cfg.validate(), ParameterError);
  const auto expect_refused = [](const PlannerConfig& bad, const std::string& field) {
    try {
      bad.validate();
      FAIL() << field;
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.field(), field);
    }
  };
  for (const double bad : {-0.1, std::nan("")}) {
    cfg = {};
    cfg.turn_clearance_m = bad;
    expect_refused(cfg, "PlannerConfig.turn_clearance_m");
    cfg = {};
    cfg.turn_band_weight = bad;
    expect_refused(cfg, "PlannerConfig.turn_band_weight");
  }
}

// Issue 15 §3: in a 0.6 m corridor with a right-angle bend, the plan cut the inner corner 0.23 m
// from it, where the robot's box could drive along the path but not turn onto the next leg. With
// the tight band the path keeps the turn clearance everywhere the corridor allows it.
TEST(AStar, KeepsTheTurnClearanceInABentCorridor) {
  // 5 cm cells; the corridor runs right along y in [1.0, 1.6] from x = 0.2 to 2.4, then up along
  // x in [1.8, 2.4] to y = 3.6. Everything else is wall.
  const double res = 0.05;
  GridGeometry g{60, 80, res, {0.0, 0.0}};
  OccupancyGrid grid(g, OccupancyGrid::kOccupied);
  auto open = [&](double x0, double y0, double x1, double y1) {
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const Vec2 c = g.center({x, y});
        if (c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1) grid.at({x, y}) = OccupancyGrid::kFree;
      }
  };
  open(0.2, 1.0, 2.4, 1.6);
  open(1.8, 1.0, 2.4, 3.6);
  const Costmap cm = inflate(grid, InflationConfig{});
  // Distance from a cell centre to the nearest occupied cell centre, by brute force.
  auto clearance = [&](Cell c) {
    double best = std::numeric_limits<double>::infinity();
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x)
        if (grid.at({x, y}) == OccupancyGrid::kOccupied) best = std::min(best, std::hypot(x - c.x, y - c.y) * res);
    return best;
  };
  const Vec2 from{0.6, 1.3}, to{2.1, 3.2};
  auto min_clearance = [&](const PlannerConfig& config) {
    AStarPlanner planner(config);
    const PlanResult r = planner.plan(cm, from, to);
    EXPECT_TRUE(r.ok());
    double m = std::numeric_limits<double>::infinity();
    for (const Cell& c : r.cells) m = std::min(m, clearance(c));
    return m;
  };
  const PlannerConfig defaults;
  EXPECT_GE(min_clearance(defaults), defaults.turn_clearance_m);
  // Without the band the cost term alone lets the path cut the inner corner.
  EXPECT_LT(min_clearance(cost_only()), defaults.turn_clearance_m);
}

// Where the only way is through the band (a door narrower than twice the turn clearance), the
// band costs but does not block.
TEST(AStar, PassesThroughTheTightBandWhereItMust) {
  std::vector<std::string> rows(9, std::string(11, '.'));
  rows[4] = std::string(11, 'h');  // a row of 252-cost cells all across
  const Costmap cm = costmap_from_rows(rows);
  AStarPlanner planner;
  const PlanResult r = planner.plan(cm, Cell{5, 0}, Cell{5, 8});
  ASSERT_EQ(r.status, PlanResult::Status::Ok);
  // Straight across: 8 steps of 0.1 m, 7 free and one 252-cost cell (1 + 3 + 3 = 7 per length).
  EXPECT_NEAR(r.cost, (7.0 + 7.0) * 0.1, 1e-9);
}

}  // namespace
}  // namespace fhdrl
