#include <fhdrl/core/error.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/mapping/log_odds_mapper.hpp>
#include <fhdrl/mapping/mapper.hpp>
#include <fhdrl/mapping/octomap_mapper.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

#include "mapping/scan_fixture.hpp"

namespace fhdrl {
namespace {

using test::single_beam;

// Hand values: natural-log odds of OctoMap's default probabilities.
const double kHit = std::log(0.7 / 0.3);     // +0.8473
const double kMiss = std::log(0.4 / 0.6);    // -0.4055
const double kMax = std::log(0.971 / 0.029); // +3.5111
const double kMin = std::log(0.1192 / 0.8808);  // -2.0000

// 12 x 5 cells of 0.1 m; the sensor sits at the centre of cell (1, 2).
const GridGeometry kGeometry{12, 5, 0.1, {0.0, 0.0}};
const Pose2 kSensor{0.15, 0.25, 0.0};

std::optional<float> log_odds_of(const Mapper& m, Cell c) {
  if (auto* l = dynamic_cast<const LogOddsMapper*>(&m)) return l->log_odds(c);
  if (auto* o = dynamic_cast<const OctoMapMapper*>(&m)) return o->log_odds(c);
  return std::nullopt;
}

std::set<std::pair<int, int>> cells_with(const OccupancyGrid& g, std::int8_t v) {
  std::set<std::pair<int, int>> out;
  for (std::size_t i = 0; i < g.data.size(); ++i)
    if (g.data[i] == v) out.insert({g.geometry.cell(i).x, g.geometry.cell(i).y});
  return out;
}

std::set<std::pair<int, int>> row_cells(int x0, int x1, int y) {
  std::set<std::pair<int, int>> out;
  for (int x = x0; x <= x1; ++x) out.insert({x, y});
  return out;
}

class MapperTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Mapper> make(const GridGeometry& g = kGeometry, const MapperConfig& c = {}) {
    return make_mapper(GetParam(), g, c);
  }
};

TEST_P(MapperTest, NameAndInitialState) {
  auto m = make();
  EXPECT_EQ(m->name(), GetParam());
  EXPECT_EQ(m->grid().geometry, kGeometry);
  EXPECT_EQ(count_cells(m->grid()).unknown, kGeometry.size());
  EXPECT_TRUE(m->last_changed().empty());
}

TEST_P(MapperTest, OneBeamFreesTheRayAndMarksTheEndpoint) {
  auto m = make();
  // 0.65 m from x = 0.15 ends at x = 0.80: the face of cell 8.
  m->integrate(single_beam(0.0, 0.65f), kSensor);
  EXPECT_EQ(cells_with(m->grid(), OccupancyGrid::kFree), row_cells(1, 7, 2));
  EXPECT_EQ(cells_with(m->grid(), OccupancyGrid::kOccupied), row_cells(8, 8, 2));
  EXPECT_EQ(count_cells(m->grid()).unknown, kGeometry.size() - 8);
  for (int x = 1; x <= 7; ++x) EXPECT_NEAR(*log_odds_of(*m, {x, 2}), kMiss, 1e-6) << x;
  EXPECT_NEAR(*log_odds_of(*m, {8, 2}), kHit, 1e-6);
  EXPECT_FALSE(log_odds_of(*m, {9, 2}).has_value());
  EXPECT_EQ(m->last_changed(), (CellRect{1, 2, 9, 3}));
}

TEST_P(MapperTest, RangeNoiseModelMarksTheHitTwoSigmaOutAndClearsOnlyToTheRange) {
  MapperConfig c;
  c.range_noise_stddev = 0.02;
  auto m = make(kGeometry, c);
  // 0.62 m from x = 0.15 ends at x = 0.77, in cell 7; the hit is marked at 0.81, in cell 8.
  m->integrate(single_beam(0.0, 0.62f), kSensor);
  EXPECT_EQ(cells_with(m->grid(), OccupancyGrid::kFree), row_cells(1, 6, 2));
  EXPECT_FALSE(log_odds_of(*m, {7, 2}).has_value()) << "free space ends at the measured range";
  EXPECT_EQ(cells_with(m->grid(), OccupancyGrid::kOccupied), row_cells(8, 8, 2));
  EXPECT_NEAR(*log_odds_of(*m, {8, 2}), kHit, 1e-6);
}

TEST_P(MapperTest, NoisyReturnsFromAWallFaceLeaveTheCellInFrontFreeUnderTheNoiseModel) {
  // A wall whose face is the boundary x = 0.80 between cells 7 and 8, 0.65 m ahead, seen by 400
  // scans with 2 cm Gaussian range noise. Half the returns end short of the face, in cell 7.
  for (const double model : {0.0, 0.02}) {
    MapperConfig c;
    c.range_noise_stddev = model;
    auto m = make(kGeometry, c);
    Rng rng(7);
    for (int k = 0; k < 400; ++k) m->integrate(single_beam(0.0, static_cast<float>(0.65 + rng.normal(0.0, 0.02))), kSensor);
    // Exact model: cell 7 takes a hit from every short return and a miss from every long one, and a
    // hit (+0.85) outweighs a miss (-0.41), so the free cell reads occupied. With the noise model it
    // takes a hit only from returns over 4 cm short (2.3 %) and still a miss from every long one.
    EXPECT_EQ(m->grid().at({7, 2}), model > 0.0 ? OccupancyGrid::kFree : OccupancyGrid::kOccupied) << model;
    EXPECT_EQ(m->grid().at({8, 2}), OccupancyGrid::kOccupied) << model;
    EXPECT_EQ(m->grid().at({6, 2}), OccupancyGrid::kFree) << model;
  }
}

TEST_P(MapperTest, RepeatedUpdatesAddUpAndSaturateAtTheClamps) {
  auto m = make();
  for (int n = 1; n <= 8; ++n) {
    m->integrate(single_beam(0.0, 0.65f), kSensor);
    EXPECT_NEAR(*log_odds_of(*m, {8, 2}), std::min(n * kHit, kMax), 1e-5) << n;
    EXPECT_NEAR(*log_odds_of(*m, {4, 2}), std::max(n * kMiss, kMin), 1e-5) << n;
  }
  EXPECT_NEAR(*log_odds_of(*m, {8, 2}), kMax, 1e-6);
  EXPECT_NEAR(*log_odds_of(*m, {4, 2}), kMin, 1e-6);
}

TEST_P(MapperTest, MissesFlipAnOccupiedCellAfterItsEvidenceIsSpent) {
  auto m = make();
  m->integrate(single_beam(0.0, 0.65f), kSensor);
  // 0.85 m ends in cell 10, so cell 8 now sees misses: 0.847 -> 0.442 -> 0.036 -> -0.369.
  m->integrate(single_beam(0.0, 0.85f), kSensor);
  m->integrate(single_beam(0.0, 0.85f), kSensor);
  EXPECT_EQ(m->grid().at({8, 2}), OccupancyGrid::kOccupied);
  EXPECT_NEAR(*log_odds_of(*m, {8, 2}), kHit + 2 * kMiss, 1e-5);
  EXPECT_TRUE(m->last_changed().empty());
  m->integrate(single_beam(0.0, 0.85f), kSensor);
  EXPECT_EQ(m->grid().at({8, 2}), OccupancyGrid::kFree);
  EXPECT_NEAR(*log_odds_of(*m, {8, 2}), kHit + 3 * kMiss, 1e-5);
  EXPECT_EQ(m->last_changed(), (CellRect{8, 2, 9, 3}));
}

TEST_P(MapperTest, NoHitClearsUpToRangeMaxWithoutAnObstacle) {
  for (float r : {LaserScan::kNoHit, 0.5f}) {  // +inf and a finite range beyond range_max
    auto m = make();
    // range_max 0.32 m from x = 0.15 stops at x = 0.47, inside cell 4, which stays unknown.
    m->integrate(single_beam(0.0, r, 0.32, 0.12), kSensor);
    EXPECT_EQ(cells_with(m->grid(), OccupancyGrid::kFree), row_cells(1, 3, 2)) << r;
    EXPECT_TRUE(cells_with(m->grid(), OccupancyGrid::kOccupied).empty()) << r;
    EXPECT_EQ(m->last_changed(), (CellRect{1, 2, 4, 3})) << r;
  }
}

TEST_P(MapperTest, RangesBelowRangeMinAndNanAreIgnored) {
  auto m = make();
  LaserScan scan = single_beam(0.0, 0.05f);
  scan.ranges.push_back(std::nanf(""));
  m->integrate(scan, kSensor);
  EXPECT_EQ(count_cells(m->grid()).unknown, kGeometry.size());
  EXPECT_TRUE(m->last_changed().empty());
}

TEST_P(MapperTest, EachCellIsUpdatedOncePerScanAndHitsBeatMisses) {
  auto m = make();
  LaserScan scan = single_beam(0.0, 0.4f);  // ends in cell 5
  scan.ranges = {0.4f, 0.6f, 0.6f};         // three beams on one line; the longer ones pass cell 5, end in 7
  m->integrate(scan, kSensor);
  for (int x : {1, 2, 3, 4, 6}) EXPECT_NEAR(*log_odds_of(*m, {x, 2}), kMiss, 1e-6) << x;
  EXPECT_NEAR(*log_odds_of(*m, {5, 2}), kHit, 1e-6);
  EXPECT_NEAR(*log_odds_of(*m, {7, 2}), kHit, 1e-6);
}

TEST_P(MapperTest, BeamsAreClippedToTheGrid) {
  auto m = make();
  // Leaving the grid: from the centre of cell (10, 2) a 0.5 m beam ends beyond x = 1.2.
  m->integrate(single_beam(0.0, 0.5f), {1.05, 0.25, 0.0});
  EXPECT_EQ(cells_with(m->grid(), OccupancyGrid::kFree), row_cells(10, 11, 2));
  EXPECT_TRUE(cells_with(m->grid(), OccupancyGrid::kOccupied).empty());
  // Entering the grid: a sensor at x = -0.25 looking +x, hit at x = 0.35 (cell 3).
  auto n = make();
  n->integrate(single_beam(0.0, 0.6f), {-0.25, 0.25, 0.0});
  EXPECT_EQ(cells_with(n->grid(), OccupancyGrid::kFree), row_cells(0, 2, 2));
  EXPECT_EQ(cells_with(n->grid(), OccupancyGrid::kOccupied), row_cells(3, 3, 2));
  // Entirely off the grid: nothing happens.
  auto o = make();
  o->integrate(single_beam(M_PI / 2, 0.3f), {-0.5, 0.25, 0.0});
  EXPECT_EQ(count_cells(o->grid()).unknown, kGeometry.size());
}

// Brute force: the cells whose open square a segment crosses (slab test per cell).
bool segment_crosses_cell(const GridGeometry& g, const Vec2& a, const Vec2& b, Cell c) {
  const Vec2 lo = g.origin + Vec2(c.x, c.y) * g.resolution, hi = lo + Vec2(g.resolution, g.resolution);
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (a[k] <= lo[k] || a[k] >= hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

TEST_P(MapperTest, RandomBeamsTraverseExactlyTheCellsTheSegmentCrosses) {
  const GridGeometry g{40, 30, 0.05, {-1.0, 0.5}};
  Rng rng(42);
  const MapperConfig config;
  for (int trial = 0; trial < 60; ++trial) {
    auto m = make(g, config);
    const Pose2 pose{rng.uniform(-0.9, 0.9), rng.uniform(0.6, 1.9), rng.uniform(-M_PI, M_PI)};
    const double angle = rng.uniform(-M_PI, M_PI);
    const float range = static_cast<float>(rng.uniform(0.13, 1.5));
    m->integrate(single_beam(angle, range), pose);
    const Vec2 a = pose.position();
    const Vec2 b = a + (range + config.hit_extension) * Vec2(std::cos(pose.yaw + angle), std::sin(pose.yaw + angle));
    const Cell end = g.cell_of(b);
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const Cell c{x, y};
        const std::int8_t expected = c == end ? OccupancyGrid::kOccupied
                                     : segment_crosses_cell(g, a, b, c) ? OccupancyGrid::kFree
                                                                        : OccupancyGrid::kUnknown;
        ASSERT_EQ(m->grid().at(c), expected) << "trial " << trial << " cell " << x << "," << y;
      }
  }
}

TEST_P(MapperTest, ResetCellsSetsCellsBackToUnknownOrToOneMiss) {
  auto m = make();
  m->integrate(single_beam(0.0, 0.5f), kSensor);  // hit at x = 0.65: cell (6, 2); misses on (1..5, 2)
  ASSERT_EQ(m->grid().at({6, 2}), OccupancyGrid::kOccupied);
  ASSERT_EQ(m->grid().at({4, 2}), OccupancyGrid::kFree);
  const CellRect changed = m->reset_cells({{{6, 2}, CellState::Unknown}, {{5, 2}, CellState::Unknown}});
  EXPECT_EQ(m->grid().at({6, 2}), OccupancyGrid::kUnknown);
  EXPECT_EQ(m->grid().at({5, 2}), OccupancyGrid::kUnknown);
  EXPECT_FALSE(log_odds_of(*m, {6, 2}).has_value()) << "never observed again";
  EXPECT_EQ(changed.x0, 5);
  EXPECT_EQ(changed.x1, 7);
  EXPECT_EQ(changed.y0, 2);
  EXPECT_EQ(changed.y1, 3);
  // Hit the cell up to the clamp, then set it free: one miss of evidence, as from unknown.
  for (int k = 0; k < 6; ++k) m->integrate(single_beam(0.0, 0.5f), kSensor);
  m->reset_cells({{{6, 2}, CellState::Free}});
  EXPECT_EQ(m->grid().at({6, 2}), OccupancyGrid::kFree);
  EXPECT_NEAR(*log_odds_of(*m, {6, 2}), kMiss, 1e-5);
  EXPECT_TRUE(m->reset_cells({{{6, 2}, CellState::Free}, {{40, 40}, CellState::Unknown}}).empty())
      << "no change, and cells off the grid are skipped";
  EXPECT_THROW(m->reset_cells({{{6, 2}, CellState::Occupied}}), ParameterError);
}

TEST_P(MapperTest, SaturatedFreeOnlyAtTheLowerClamp) {
  auto m = make();
  const std::size_t traced = kGeometry.index({4, 2}), hit = kGeometry.index({6, 2});
  // Each scan is one miss on the traced cell: -0.405 per scan, clamped at -2.0 after five.
  for (int k = 1; k <= 5; ++k) {
    m->integrate(single_beam(0.0, 0.5f), kSensor);
    EXPECT_EQ(m->saturated_free(traced), kMiss * k <= kMin) << "after " << k << " scans";
  }
  EXPECT_TRUE(m->saturated_free(traced));
  EXPECT_FALSE(m->saturated_free(hit)) << "occupied";
  EXPECT_FALSE(m->saturated_free(kGeometry.index({9, 4}))) << "unknown";
}

INSTANTIATE_TEST_SUITE_P(Backends, MapperTest, ::testing::Values("logodds", "octomap"),
                         [](const auto& info) { return info.param; });

TEST(MapperConfig, DefaultsAreValidAndBadFieldsAreNamed) {
  EXPECT_NO_THROW(MapperConfig{}.validate());
  auto field_of = [](MapperConfig c) -> std::string {
    try {
      c.validate();
    } catch (const ParameterError& e) {
      return e.field();
    }
    return "";
  };
  MapperConfig c;
  c.prob_hit = 0.4;
  EXPECT_EQ(field_of(c), "MapperConfig.prob_hit");
  c = {};
  c.prob_miss = 0.6;
  EXPECT_EQ(field_of(c), "MapperConfig.prob_miss");
  c = {};
  c.clamp_min = 0.6;
  EXPECT_EQ(field_of(c), "MapperConfig.clamp_min");
  c = {};
  c.clamp_max = 1.0;
  EXPECT_EQ(field_of(c), "MapperConfig.clamp_max");
  c = {};
  c.occupancy_threshold = 0.0;
  EXPECT_EQ(field_of(c), "MapperConfig.occupancy_threshold");
  c = {};
  c.hit_extension = -1.0;
  EXPECT_EQ(field_of(c), "MapperConfig.hit_extension");
  c = {};
  c.range_noise_stddev = 0.5;
  EXPECT_EQ(field_of(c), "MapperConfig.range_noise_stddev");
  c = {};
  c.prob_hit = 1.5;
  try {
    c.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
}

TEST(MakeMapper, RejectsUnknownNamesAndEmptyGeometry) {
  EXPECT_THROW(make_mapper("gmapping", kGeometry), ParameterError);
  EXPECT_THROW(make_mapper("logodds", GridGeometry{0, 5, 0.1, {0, 0}}), ParameterError);
  EXPECT_THROW(make_mapper("octomap", GridGeometry{5, 5, 0.0, {0, 0}}), ParameterError);
  MapperConfig bad;
  bad.prob_miss = 0.0;
  EXPECT_THROW(make_mapper("octomap", kGeometry, bad), ParameterError);
}

}  // namespace
}  // namespace fhdrl
