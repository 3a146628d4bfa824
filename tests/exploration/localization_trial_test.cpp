// The trial under localization error: the mapper and the loop use the estimate, the metrics the
// truth; map accuracy against the ground truth.
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/exploration/trial_report.hpp>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>

#include "exploration/world_builder.hpp"

namespace fhdrl {
namespace {

using test::make_world;

OccupancyGrid two_rooms() { return make_world(6.0, 4.0, {{2.9, 0.0, 3.1, 1.4}, {2.9, 2.6, 3.1, 4.0}}); }

// Mapped occupied cells that land on a true wall when moved back by `shift` cells.
int walls_matching(const OccupancyGrid& mine, const OccupancyGrid& truth, Cell shift) {
  int n = 0;
  const GridGeometry& g = mine.geometry;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      if (!mine.is_occupied({x, y})) continue;
      const Cell t{x - shift.x, y - shift.y};
      if (g.contains(t) && truth.is_occupied(t)) ++n;
    }
  return n;
}

TEST(MapAccuracy, CountsAgreementOverTheCellsTheMapKnows) {
  OccupancyGrid truth(GridGeometry{4, 1, 0.05, {0.0, 0.0}}, OccupancyGrid::kFree);
  truth.at({3, 0}) = OccupancyGrid::kOccupied;
  truth.at({2, 0}) = OccupancyGrid::kUnknown;
  OccupancyGrid mine(truth.geometry, OccupancyGrid::kUnknown);
  mine.at({0, 0}) = OccupancyGrid::kFree;      // agrees
  mine.at({1, 0}) = OccupancyGrid::kOccupied;  // disagrees
  mine.at({2, 0}) = OccupancyGrid::kFree;      // the truth does not know: not compared
  mine.at({3, 0}) = OccupancyGrid::kOccupied;  // agrees
  const MapAccuracy a = map_accuracy(mine, truth);
  EXPECT_EQ(a.known_cells, 4);
  EXPECT_EQ(a.compared_cells, 3);
  EXPECT_EQ(a.agreeing_cells, 2);
  EXPECT_NEAR(a.agreement_pct, 200.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.free_agreement_pct, 100.0);
  EXPECT_DOUBLE_EQ(a.occupied_agreement_pct, 50.0);
}

TEST(LocalizationTrial, TheMapperUsesTheEstimate) {
  // A constant offset (yaw error off, correlation time far beyond the run) shifts the mapped walls.
  const OccupancyGrid world = two_rooms();
  ExplorationConfig config;
  config.sim.localization.error_xy_m = 0.3;
  config.sim.localization.error_yaw_rad = 0.0;
  config.sim.localization.correlation_time_s = 1e6;
  ExplorationTrial trial(world, config, {1.0, 2.0, 0.0}, 2);
  const Vec2 offset = trial.estimated_pose().position() - trial.pose().position();
  EXPECT_EQ(trial.estimated_pose().yaw, trial.pose().yaw);
  for (int k = 0; k < 60 && trial.tick(); ++k) {
  }
  const Vec2 drift = trial.estimated_pose().position() - trial.pose().position() - offset;
  EXPECT_LT(drift.norm(), 0.01);
  const double res = world.geometry.resolution;
  const Cell shift{static_cast<int>(std::lround(offset.x() / res)), static_cast<int>(std::lround(offset.y() / res))};
  ASSERT_GE(std::abs(shift.x) + std::abs(shift.y), 2) << "seed 2 draws a small offset: pick another";
  const int shifted = walls_matching(trial.explored(), world, shift);
  const int unshifted = walls_matching(trial.explored(), world, {0, 0});
  EXPECT_GT(shifted, 2 * unshifted + 20) << "walls are mapped where the estimate puts them";
  // The metrics stay ground truth: the trajectory starts at the true start.
  EXPECT_EQ(trial.result().trajectory.front(), Vec2(1.0, 2.0));
  EXPECT_LT(map_accuracy(trial.explored(), world).occupied_agreement_pct, 50.0);
}

TEST(LocalizationTrial, DefaultsKeepTheTruthAndReportZeroError) {
  const OccupancyGrid world = two_rooms();
  ExplorationConfig config;
  config.loop.time_limit_s = 1200.0;
  config.selector = "nf";
  ExplorationTrial trial(world, config, {1.0, 2.0, 0.0}, 1);
  const TrialResult& r = trial.run();
  EXPECT_GT(r.localization.samples, 0);
  EXPECT_EQ(r.localization.max_xy_m, 0.0);
  EXPECT_EQ(r.localization.max_yaw_rad, 0.0);
  EXPECT_GT(r.map_accuracy.known_cells, 1000);
  EXPECT_GT(r.map_accuracy.agreement_pct, 97.0);
  const nlohmann::json j = nlohmann::json::parse(deterministic_summary_json(r, {"two_rooms", "nf", "classical", 1, {}, 0.0}));
  EXPECT_EQ(j["map_accuracy"]["known_cells"].get<long long>(), r.map_accuracy.known_cells);
  EXPECT_DOUBLE_EQ(j["map_accuracy"]["agreement_pct"].get<double>(), r.map_accuracy.agreement_pct);
  EXPECT_TRUE(j.contains("localization_error"));
}

TEST(LocalizationTrial, TwoRoomsCompleteUnderAFiveCentimetreTwoDegreeError) {
  const OccupancyGrid world = two_rooms();
  ExplorationConfig config;
  config.loop.time_limit_s = 1200.0;
  config.selector = "nf";
  config.sim.lidar.noise_stddev = 0.02;
  config.sim.lidar.dropout = 0.05;
  config.sim.localization.error_xy_m = 0.05;
  config.sim.localization.error_yaw_rad = 2.0 * M_PI / 180.0;
  ExplorationTrial a(world, config, {1.0, 2.0, 0.0}, 1);
  const TrialResult& r = a.run();
  EXPECT_TRUE(r.completed) << to_string(r.end_reason);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.localization.mean_xy_m, 0.005);
  EXPECT_LE(r.localization.max_xy_m, 0.05 + 1e-9);
  EXPECT_LE(r.localization.max_yaw_rad, 2.0 * M_PI / 180.0 + 1e-9);
  EXPECT_GT(r.map_accuracy.agreement_pct, 80.0);  // lidar noise alone leaves about 86 % on scenario I
  // Seeded: the same seed gives the same run.
  ExplorationTrial b(world, config, {1.0, 2.0, 0.0}, 1);
  const TrialResult& s = b.run();
  EXPECT_EQ(deterministic_summary_json(r, {"w", "nf", "classical", 1, {}, 0.0}),
            deterministic_summary_json(s, {"w", "nf", "classical", 1, {}, 0.0}));
}

}  // namespace
}  // namespace fhdrl
