#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/planning/inflation.hpp>

#include <gtest/gtest.h>

#include "planning/squared_distance.hpp"
#include "test_paths.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

namespace fhdrl {
namespace {

// Nav2's cost written out independently of the library: distance in cells, resolution m/cell.
int expected_cost(double d_cells, double resolution, const InflationConfig& c) {
  const int cutoff = static_cast<int>(std::ceil(c.inflation_radius / resolution));
  if (d_cells > cutoff) return -1;  // not touched by inflation
  if (d_cells == 0.0) return 254;
  if (d_cells * resolution <= c.inscribed_radius) return 253;
  return static_cast<int>(252.0 * std::exp(-c.cost_scaling_factor * (d_cells * resolution - c.inscribed_radius)));
}

OccupancyGrid single_obstacle(int size, Cell obstacle, double resolution = 0.05) {
  OccupancyGrid grid(GridGeometry{size, size, resolution, {0.0, 0.0}}, OccupancyGrid::kFree);
  grid.at(obstacle) = OccupancyGrid::kOccupied;
  return grid;
}

TEST(SquaredDistanceTransform, EqualsTheNearestObstacleByBruteForce) {
  // Random windows from 1 x 1 to 40 x 40, from one obstacle to dense ones, and none at all.
  Rng rng(3);
  std::vector<std::int64_t> out, cells;
  std::vector<double> breaks;
  for (int trial = 0; trial < 300; ++trial) {
    const int w = 1 + static_cast<int>(rng.uniform_int(40)), h = 1 + static_cast<int>(rng.uniform_int(40));
    const double density = trial % 3 == 0 ? 0.002 : rng.uniform(0.0, 0.3);
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h, 1);
    for (auto& m : mask) m = rng.uniform() < density ? 0 : 1;
    if (trial % 7 == 0) mask[rng.uniform_int(mask.size())] = 0;
    planning_detail::squared_distance_transform(mask.data(), w, h, out, cells, breaks);
    ASSERT_EQ(out.size(), mask.size());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        std::int64_t best = planning_detail::kUnreachable;
        for (int oy = 0; oy < h; ++oy)
          for (int ox = 0; ox < w; ++ox)
            if (mask[static_cast<std::size_t>(oy) * w + ox] == 0)
              best = std::min<std::int64_t>(best, (x - ox) * (x - ox) + (y - oy) * (y - oy));
        ASSERT_EQ(out[static_cast<std::size_t>(y) * w + x], best) << w << " x " << h << " at " << x << ", " << y;
      }
  }
}

TEST(Inflation, HandComputedCostsAroundOneObstacle) {
  const InflationConfig config;  // 0.21 m inscribed, 0.55 m inflation, 3.0 /m, 0.05 m cells
  const Costmap cm = inflate(single_obstacle(31, {15, 15}), config);
  EXPECT_EQ(cm.at({15, 15}), 254);
  EXPECT_EQ(cm.at({19, 15}), 253);  // 4 cells = 0.20 m <= 0.21
  EXPECT_EQ(cm.at({18, 18}), 250);  // sqrt(18) = 4.243 cells = 0.2121 m > 0.21: 252 e^(-0.0064) = 250.4
  EXPECT_EQ(cm.at({20, 15}), 223);  // 0.25 m: 252 e^(-3 * 0.04) = 223.5
  EXPECT_EQ(cm.at({26, 15}), 90);   // 0.55 m: 252 e^(-3 * 0.34) = 90.9
  EXPECT_EQ(cm.at({22, 23}), 96);   // sqrt(113) = 10.63 cells, 0.5315 m: 252 e^(-0.9645) = 96.05
  EXPECT_EQ(cm.at({27, 15}), 0);    // 12 cells > ceil(0.55 / 0.05) = 11
  EXPECT_EQ(cm.at({23, 23}), 0);    // 11.31 cells
  EXPECT_EQ(cm.at({0, 0}), 0);
}

TEST(Inflation, EveryCellMatchesTheFormula) {
  InflationConfig config;
  config.inscribed_radius = 0.17;
  config.inflation_radius = 0.62;
  config.cost_scaling_factor = 5.5;
  const double res = 0.04;
  const Cell obstacle{9, 13};
  const Costmap cm = inflate(single_obstacle(40, obstacle, res), config);
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) {
      const double d = std::hypot(x - obstacle.x, y - obstacle.y);
      const int want = expected_cost(d, res, config);
      EXPECT_EQ(cm.at({x, y}), want < 0 ? 0 : want) << "cell " << x << "," << y << " d=" << d;
    }
  }
}

TEST(Inflation, NearestObstacleWinsAndGridStatesMap) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    ..............
    .#..........#.
    ..............
    ......??......
    ..............
  )");
  const InflationConfig config;
  const Costmap cm = inflate(grid, config);
  EXPECT_EQ(cm.geometry, grid.geometry);
  // Obstacles at (1,3) and (12,3); (6,3) is 5 cells from the left one, 6 from the right.
  EXPECT_EQ(cm.at({1, 3}), 254);
  EXPECT_EQ(cm.at({12, 3}), 254);
  EXPECT_EQ(cm.at({6, 3}), expected_cost(5.0, 0.05, config));
  EXPECT_EQ(cm.at({7, 3}), expected_cost(5.0, 0.05, config));  // 5 from the right one
  EXPECT_EQ(cm.at({2, 2}), 253);
  // Unknown (6,1) and (7,1): sqrt(25 + 4) = 5.39 cells -> cost 21x < 253, so they stay 255.
  EXPECT_EQ(cm.at({6, 1}), 255);
  EXPECT_EQ(cm.at({7, 1}), 255);
  InflationConfig unknown = config;
  unknown.inflate_unknown = true;
  const Costmap cu = inflate(grid, unknown);
  EXPECT_EQ(cu.at({6, 1}), expected_cost(std::sqrt(29.0), 0.05, config));
  EXPECT_EQ(cu.at({6, 3}), cm.at({6, 3}));
}

TEST(Inflation, UnknownCellsTakeOnlyInscribedCostsByDefault) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    ?????????????????????????
    ?????????????????????????
    ????????????#????????????
  )");
  const InflationConfig config;
  const Costmap cm = inflate(grid, config);
  EXPECT_EQ(cm.at({12, 0}), 254);
  EXPECT_EQ(cm.at({16, 0}), 253);  // 4 cells: inscribed overwrites unknown
  EXPECT_EQ(cm.at({15, 2}), 253);  // sqrt(13) = 3.6 cells
  EXPECT_EQ(cm.at({17, 0}), 255);  // 5 cells: 223 < 253 keeps unknown
  EXPECT_EQ(cm.at({24, 0}), 255);
  InflationConfig unk = config;
  unk.inflate_unknown = true;
  const Costmap cu = inflate(grid, unk);
  EXPECT_EQ(cu.at({17, 0}), 223);
  EXPECT_EQ(cu.at({23, 0}), expected_cost(11.0, 0.05, config));
  EXPECT_EQ(cu.at({24, 0}), 255);  // 12 cells: outside the cut-off
}

TEST(Inflation, NoObstaclesAndZeroRadius) {
  const OccupancyGrid grid = grid_from_ascii(R"(
    ..??
    ....
  )");
  const Costmap cm = inflate(grid, InflationConfig{});
  EXPECT_EQ(cm.at({0, 0}), 0);
  EXPECT_EQ(cm.at({2, 1}), 255);
  InflationConfig none;
  none.inscribed_radius = 0.0;
  none.inflation_radius = 0.0;
  const Costmap only_lethal = inflate(single_obstacle(5, {2, 2}), none);
  int lethal = 0, free = 0;
  for (auto v : only_lethal.data) {
    lethal += v == 254 ? 1 : 0;
    free += v == 0 ? 1 : 0;
  }
  EXPECT_EQ(lethal, 1);
  EXPECT_EQ(free, 24);
}

TEST(Inflation, ReusesOutputStorageAndInflaterBuffers) {
  const OccupancyGrid a = single_obstacle(25, {3, 3});
  const OccupancyGrid b = single_obstacle(25, {20, 20});
  Costmap out;
  inflate(a, InflationConfig{}, out);
  const auto* storage = out.data.data();
  inflate(b, InflationConfig{}, out);
  EXPECT_EQ(out.data.data(), storage);
  EXPECT_EQ(out.at({20, 20}), 254);
  EXPECT_EQ(out.at({3, 3}), 0);  // nothing left over from the previous grid

  CostmapInflater inflater(InflationConfig{});
  Costmap again;
  inflater.inflate(a, again);
  inflater.inflate(b, again);
  EXPECT_EQ(again.data, out.data);
  // A different resolution rebuilds the cost table: 0.1 m cells put 0.25 m at 2.5 cells.
  OccupancyGrid coarse = single_obstacle(25, {12, 12}, 0.1);
  inflater.inflate(coarse, again);
  EXPECT_EQ(again.at({14, 12}), 253);  // 0.2 m
  EXPECT_EQ(again.at({15, 12}), expected_cost(3.0, 0.1, InflationConfig{}));
  // Nav2's whole-cell cut-off: ceil(0.55 / 0.1) = 6 cells, so 0.6 m is still inflated (78), 0.7 m not.
  EXPECT_EQ(again.at({12, 18}), 78);  // 252 e^(-3 * 0.39) = 78.2
  EXPECT_EQ(again.at({12, 19}), 0);
  EXPECT_EQ(CostmapInflater::cost_at_distance(3.0, 0.1, InflationConfig{}), expected_cost(3.0, 0.1, InflationConfig{}));
}

TEST(Inflation, ValidateNamesTheField) {
  const auto field_of = [](InflationConfig c) -> std::string {
    try {
      c.validate();
    } catch (const ParameterError& e) {
      return e.field();
    }
    return "";
  };
  InflationConfig c;
  EXPECT_EQ(field_of(c), "");
  c.inscribed_radius = -0.1;
  EXPECT_EQ(field_of(c), "InflationConfig.inscribed_radius");
  c = InflationConfig{};
  c.inflation_radius = 0.1;  // below inscribed 0.21
  EXPECT_EQ(field_of(c), "InflationConfig.inflation_radius");
  c = InflationConfig{};
  c.cost_scaling_factor = -1.0;
  EXPECT_EQ(field_of(c), "InflationConfig.cost_scaling_factor");
  c = InflationConfig{};
  c.inflation_radius = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(field_of(c), "InflationConfig.inflation_radius");
  c = InflationConfig{};
  c.cost_scaling_factor = -2.0;
  try {
    inflate(single_obstacle(3, {1, 1}), c);
    ADD_FAILURE() << "no exception";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos) << e.what();
  }
}

// A brute-force nearest-obstacle search on a crop of a real map.
TEST(InflationSharedMap, MatchesBruteForceOnACrop) {
  const std::string maps = test::shared_maps();
  const std::string yaml = maps.empty() ? "" : maps + "/tb_stage_maze.yaml";
  if (maps.empty() || !std::filesystem::exists(yaml)) GTEST_SKIP() << "shared maps not available";
  const OccupancyGrid full = load_map(yaml).grid;
  const int w = std::min(70, full.width()), h = std::min(70, full.height());
  const int x0 = (full.width() - w) / 2, y0 = (full.height() - h) / 2;
  OccupancyGrid crop(GridGeometry{w, h, full.geometry.resolution, {0.0, 0.0}});
  int lethal = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      crop.at({x, y}) = full.at({x0 + x, y0 + y});
      lethal += crop.is_occupied({x, y}) ? 1 : 0;
    }
  ASSERT_GT(lethal, 0);
  InflationConfig config;
  config.inflate_unknown = true;
  const Costmap cm = inflate(crop, config);
  const double res = crop.geometry.resolution;
  const int r = static_cast<int>(std::ceil(config.inflation_radius / res));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double best = std::numeric_limits<double>::infinity();
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const Cell c{x + dx, y + dy};
          if (crop.geometry.contains(c) && crop.is_occupied(c)) best = std::min(best, std::hypot(dx, dy));
        }
      const int base = crop.is_occupied({x, y}) ? 254 : (crop.is_unknown({x, y}) ? 255 : 0);
      const int inflated = expected_cost(best, res, config);
      int want = base;
      if (inflated >= 0) want = base == 255 ? (inflated > 0 ? inflated : 255) : std::max(base, inflated);
      ASSERT_EQ(cm.at({x, y}), want) << "cell " << x << "," << y << " nearest " << best;
    }
  }
}

}  // namespace
}  // namespace fhdrl

namespace fhdrl {
namespace {

// The exploration loop refreshes only around what the mapper changed; the result must be the
// costmap a full inflation of the new grid gives, cell for cell.
TEST(Inflation, RegionUpdateEqualsFullInflation) {
  GridGeometry g{120, 90, 0.05, {0.0, 0.0}};
  OccupancyGrid grid(g, OccupancyGrid::kUnknown);
  CostmapInflater inflater(InflationConfig{});
  Costmap incremental(g);  // all 255: the costmap of an all-unknown grid
  std::uint64_t state = 12345;
  auto next = [&state](int n) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int>((state >> 33) % static_cast<std::uint64_t>(n));
  };
  for (int round = 0; round < 40; ++round) {
    // Change a random rectangle to a random mix of free, occupied and unknown cells.
    const int x0 = next(g.width), y0 = next(g.height);
    const CellRect changed = CellRect{x0, y0, x0 + 1 + next(30), y0 + 1 + next(30)}.clipped(g.bounds());
    for (int y = changed.y0; y < changed.y1; ++y)
      for (int x = changed.x0; x < changed.x1; ++x) {
        const int r = next(10);
        grid.at({x, y}) = r < 6 ? OccupancyGrid::kFree : (r < 8 ? OccupancyGrid::kOccupied : OccupancyGrid::kUnknown);
      }
    inflater.inflate_region(grid, changed, incremental);
    const Costmap full = inflate(grid, InflationConfig{});
    ASSERT_EQ(incremental.data, full.data) << "round " << round;
  }
}

}  // namespace
}  // namespace fhdrl
