#include <fhdrl/control/controller.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/explorable_area.hpp>
#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/exploration/trial_report.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <string>

#include "exploration/world_builder.hpp"
#include "test_paths.hpp"

namespace fhdrl {
namespace {

using test::data_dir;
using test::make_world;

ExplorationConfig fast_config() {
  ExplorationConfig c;
  c.loop.time_limit_s = 1200.0;
  return c;
}

// Two rooms joined by a 1.2 m door: small enough to run in a second.
OccupancyGrid two_rooms() { return make_world(6.0, 4.0, {{2.9, 0.0, 3.1, 1.4}, {2.9, 2.6, 3.1, 4.0}}); }

TEST(ExplorableArea, CountsOnlyWhatTheFootprintReaches) {
  // A room behind a 0.3 m gap (narrower than the 0.42 m robot) must not count.
  const OccupancyGrid world = make_world(6.0, 3.0, {{2.9, 0.0, 3.1, 1.35}, {2.9, 1.65, 3.1, 3.0}});
  const ExplorableArea area(world, {1.0, 1.5, 0.0}, InflationConfig{});
  const GridGeometry& g = world.geometry;
  EXPECT_TRUE(area.mask()[g.index(g.cell_of({1.0, 1.5}))]);
  EXPECT_TRUE(area.mask()[g.index(g.cell_of({0.2, 0.2}))]) << "strips along the walls count";
  EXPECT_FALSE(area.mask()[g.index(g.cell_of({4.5, 1.5}))]) << "the room behind the gap is not reachable";
  // Left room interior: 2.75 x 2.7 m of free cells, all within reach of the robot.
  EXPECT_NEAR(area.area_m2(), 2.75 * 2.7, 0.35);
}

TEST(ExplorableArea, DoesNotReachThroughAThinWall) {
  // A wall one cell thick (column 60) seals off the right half. The body's reach is one cell wider
  // than the disc the centre keeps clear, so a centre five cells from the wall has the sealed
  // column 61 within reach of its disc, but not in sight: it must not count.
  const OccupancyGrid world = make_world(6.0, 3.0, {{3.0, 0.0, 3.04, 3.0}});
  const ExplorableArea area(world, {1.0, 1.5, 0.0}, InflationConfig{});
  const GridGeometry& g = world.geometry;
  ASSERT_TRUE(world.is_occupied({60, 30}));
  EXPECT_FALSE(world.is_occupied({61, 30}));
  for (int y = 0; y < g.height; ++y) EXPECT_FALSE(area.mask()[g.index({61, y})]) << "row " << y;
  // Every free cell of the left room counts: columns 3..59 (0.15 m wall, then the thin wall at
  // 3.0 m) and rows 3..56, the strips along the walls included.
  EXPECT_EQ(area.cell_count(), 57u * 54u);
}

TEST(ExplorableArea, AFreeRayStreakIntoUnknownSpaceIsNotReachable) {
  // A scanned map: the right half (columns 60 on) was never mapped, but one free cell wide ray
  // streak (row 30) runs from the room 2.5 m into it. The simulator's walls are the occupied and the
  // unknown cells, so the robot can enter neither the unknown half nor the streak.
  OccupancyGrid world = make_world(6.0, 3.0, {});
  const GridGeometry& g = world.geometry;
  for (int y = 3; y < 57; ++y)
    for (int x = 60; x < 117; ++x) world.at({x, y}) = OccupancyGrid::kUnknown;
  for (int x = 60; x < 110; ++x) world.at({x, 30}) = OccupancyGrid::kFree;
  const ExplorableArea area(world, {1.0, 1.5, 0.0}, InflationConfig{});
  // The room's centres keep 0.21 m from the unknown cells, so they stop at column 55; the body's
  // reach, six cells, sees two cells into the streak and no further.
  EXPECT_TRUE(area.mask()[g.index({61, 30})]);
  for (int x = 62; x < 110; ++x) EXPECT_FALSE(area.mask()[g.index({x, 30})]) << "column " << x;
  EXPECT_EQ(area.cell_count(), 57u * 54u + 2u);
  // Where unknown cells are open (sim.treat_unknown_as_solid off), the centre follows the streak.
  const ExplorableArea open(world, {1.0, 1.5, 0.0}, InflationConfig{}, false);
  for (int x = 60; x < 110; ++x) EXPECT_TRUE(open.mask()[g.index({x, 30})]) << "column " << x;
}

TEST(ExplorableArea, MissedPatchesAreWhatTheRateMisses) {
  const OccupancyGrid world = make_world(6.0, 3.0, {{3.0, 0.0, 3.04, 3.0}});
  const ExplorableArea area(world, {1.0, 1.5, 0.0}, InflationConfig{});
  // A map that knows the whole world but a 3 x 4 block (columns 10-12, rows 20-23) and a 2 x 2 block
  // (columns 40-41, rows 5-6) of the left room, and everything behind the thin wall, which does not count.
  OccupancyGrid explored = world;
  for (int y = 0; y < world.geometry.height; ++y)
    for (int x = 61; x < world.geometry.width; ++x) explored.at({x, y}) = OccupancyGrid::kUnknown;
  for (int y = 20; y <= 23; ++y)
    for (int x = 10; x <= 12; ++x) explored.at({x, y}) = OccupancyGrid::kUnknown;
  for (int y = 5; y <= 6; ++y)
    for (int x = 40; x <= 41; ++x) explored.at({x, y}) = OccupancyGrid::kUnknown;
  explored.at({40, 5}) = OccupancyGrid::kOccupied;  // a smeared wall: not free either, and counted apart
  const std::vector<MissedPatch> patches = area.missed_patches(explored);
  ASSERT_EQ(patches.size(), 2u);
  EXPECT_EQ(patches[0].cells, 12);
  EXPECT_NEAR(patches[0].area_m2, 12 * 0.05 * 0.05, 1e-12);
  EXPECT_NEAR(patches[0].centroid.x(), 11.5 * 0.05, 1e-9);  // centre of column 11
  EXPECT_NEAR(patches[0].centroid.y(), 22.0 * 0.05, 1e-9);  // between the centres of rows 21 and 22
  EXPECT_EQ(patches[0].marked_occupied, 0);
  EXPECT_EQ(patches[1].cells, 4);
  EXPECT_EQ(patches[1].marked_occupied, 1);
  EXPECT_NEAR(patches[1].centroid.x(), 41.0 * 0.05, 1e-9);
  EXPECT_NEAR(patches[1].centroid.y(), 6.0 * 0.05, 1e-9);
  EXPECT_NEAR(area.exploration_rate(explored), 100.0 * (57.0 * 54.0 - 16.0) / (57.0 * 54.0), 1e-9);
}

TEST(ExplorableArea, RejectsStartInWall) {
  const OccupancyGrid world = two_rooms();
  EXPECT_THROW(ExplorableArea(world, {3.0, 0.5, 0.0}, InflationConfig{}), ParameterError);
}

TEST(ExplorationTrial, TwoRoomsCompleteWithoutCollision) {
  const OccupancyGrid world = two_rooms();
  for (const std::string& selector : selector_names()) {
    ExplorationConfig config = fast_config();
    config.selector = selector;
    ExplorationTrial trial(world, config, {1.0, 2.0, 0.0}, 1);
    const TrialResult& r = trial.run();
    EXPECT_TRUE(r.completed) << selector << ": " << to_string(r.end_reason);
    EXPECT_GE(r.exploration_rate, 97.0) << selector;
    EXPECT_EQ(r.collisions, 0) << selector;
    EXPECT_GE(r.goals, 1) << selector;
    EXPECT_GT(r.distance_m, 1.0) << selector << ": the second room cannot be seen from the start";
    ASSERT_FALSE(r.timeline.empty());
    EXPECT_NEAR(r.timeline.back().exploration_rate, r.exploration_rate, 1e-9);
    for (std::size_t i = 1; i < r.timeline.size(); ++i) {
      EXPECT_GE(r.timeline[i].t_s, r.timeline[i - 1].t_s);
      EXPECT_GE(r.timeline[i].distance_m, r.timeline[i - 1].distance_m);
    }
  }
}

TEST(ExplorationTrial, SameSeedSameSummaryBitForBit) {
  const LoadedMap map = load_map(data_dir() + "/maps/scenario1.yaml");
  ExplorationConfig config = fast_config();
  config.sim.obstacles.count = 2;  // moving obstacles draw from the seed too
  auto run = [&](std::uint64_t seed) {
    const Pose2 start = default_start_pose(map.grid, config, seed);
    ExplorationTrial trial(map.grid, config, start, seed);
    const TrialResult& r = trial.run();
    return deterministic_summary_json(r, {"scenario1", config.selector, "classical", seed, start, 0.0}) +
           timeline_csv(r);
  };
  const std::string a = run(7);
  EXPECT_EQ(a, run(7));
  EXPECT_NE(a, run(8));
}

// The trial keeps its exploration rate from the mapper's changed cells; after every tick it must
// equal a full count over the whole map, on two maps and with the OctoMap backend too.
TEST(ExplorableArea, TrackedRateEqualsAFullCountAfterEveryTick) {
  const std::pair<const char*, const char*> runs[] = {{"scenario1", "logodds"}, {"scenario1", "octomap"}, {"scenario2", "logodds"}};
  for (const auto& [name, mapper] : runs) {
    const LoadedMap map = load_map(data_dir() + "/maps/" + name + ".yaml");
    {
      ExplorationConfig config = fast_config();
      config.loop.time_limit_s = 120.0;
      config.mapper = mapper;
      const Pose2 start = default_start_pose(map.grid, config, 3);
      const ExplorableArea area(map.grid, start, config.inflation);
      ExplorationTrial trial(map.grid, config, start, 3);
      int ticks = 0;
      trial.run([&](const ExplorationTrial& t) {
        ASSERT_EQ(t.exploration_rate(), area.exploration_rate(t.explored())) << name << " " << mapper << " tick " << ticks;
        ++ticks;
      });
      EXPECT_GT(ticks, 100);
      EXPECT_GT(trial.exploration_rate(), 10.0) << name;
    }
  }
}

TEST(ExplorationTrial, ScenarioOneCompletes) {
  const LoadedMap map = load_map(data_dir() + "/maps/scenario1.yaml");
  // Seed 7 stood still at 44 % (RegulatedPurePursuit.BlockedWhileFacingOffPathTurnsTowardTheCarrotInstead).
  for (std::uint64_t seed : {1, 2, 7}) {
    const ExplorationConfig config = fast_config();
    ExplorationTrial trial(map.grid, config, default_start_pose(map.grid, config, seed), seed);
    const TrialResult& r = trial.run();
    EXPECT_TRUE(r.completed) << "seed " << seed;
    EXPECT_GE(r.exploration_rate, 97.0) << "seed " << seed;
    EXPECT_EQ(r.collisions, 0) << "seed " << seed;
  }
}

// --- the failure modes explore_lite users reported (docs/design/references.md, "explore_lite failure modes") ---

// Scenario II with six moving obstacles, seed 4: one of them crosses the start room's door while the
// robot first looks at it, and its marks seal the room unless they are taken back (8.6 % explored
// when frontiers had to be 0.75 m long; 87 % since a narrower frontier across a passage counts, the
// run still ends short of the rest).
TEST(MovingObstacles, MarksOfWhatMovedAreTakenBackAndTheRunCompletes) {
  const LoadedMap map = load_map(data_dir() + "/maps/scenario2.yaml");
  ExplorationConfig config = fast_config();
  config.loop.time_limit_s = 3600.0;  // the loop may wait for obstacles; this is no timing test
  config.selector = "nf";
  config.sim.obstacles.count = 6;
  const std::uint64_t seed = 4;
  const Pose2 start = default_start_pose(map.grid, config, seed);
  {
    ExplorationConfig off = config;
    off.moved_obstacles.enabled = false;
    ExplorationTrial trial(map.grid, off, start, seed);
    const TrialResult& r = trial.run();
    EXPECT_FALSE(r.completed) << "without the eraser the map stays sealed: " << r.exploration_rate << " %";
    EXPECT_LT(r.exploration_rate, 97.0);
    EXPECT_EQ(r.moving_marks_taken_back, 0);
  }
  ExplorationTrial trial(map.grid, config, start, seed);
  const TrialResult& r = trial.run();
  EXPECT_TRUE(r.completed) << to_string(r.end_reason) << " at " << r.exploration_rate << " %";
  EXPECT_GE(r.exploration_rate, 97.0);
  EXPECT_GT(r.moving_marks_taken_back, 0);
  for (const CollisionEvent& e : r.collision_events) EXPECT_TRUE(e.dynamic) << "no static contact at t = " << e.t_s;
}

TEST(ExplorationTrial, TimeLimitGrowsWithTheExplorableArea) {
  const OccupancyGrid world = two_rooms();
  ExplorationConfig config = fast_config();
  config.selector = "nf";
  config.loop.time_limit_s = 2.0;  // a limit set is the limit exactly, as --time-limit
  {
    ExplorationTrial trial(world, config, {1.0, 2.0, 0.0}, 1);
    const TrialResult& r = trial.run();
    EXPECT_EQ(r.end_reason, EndReason::TimeLimit);
    EXPECT_DOUBLE_EQ(r.time_limit_s, 2.0);
    EXPECT_NEAR(r.time_s, 2.0, 0.06);
  }
  config.loop.time_limit_s = 0.0;  // from the map
  for (const double per_m2 : {20.0, 1000.0}) {
    config.loop.time_limit_per_m2_s = per_m2;
    ExplorationTrial trial(world, config, {1.0, 2.0, 0.0}, 1);
    const TrialResult& r = trial.run();
    EXPECT_DOUBLE_EQ(r.time_limit_s, std::max(kDefaultTimeLimitS, per_m2 * r.explorable_area_m2)) << per_m2;
    EXPECT_TRUE(r.completed) << to_string(r.end_reason);
    if (per_m2 == 1000.0) {
      EXPECT_GT(r.time_limit_s, kDefaultTimeLimitS) << "two rooms of ~20 m² at 1000 s per m²";
    }
  }
}

TEST(FailureModes, UnreachableFrontierBehindNarrowGapEndsTheRun) {
  // The lidar sees through a 0.3 m gap into a second room the robot cannot enter: the frontier
  // there is unreachable, the run still ends (completed) and never collides trying.
  const OccupancyGrid world = make_world(6.0, 3.0, {{2.9, 0.0, 3.1, 1.35}, {2.9, 1.65, 3.1, 3.0}});
  ExplorationTrial trial(world, fast_config(), {1.5, 1.5, 0.0}, 1);
  const TrialResult& r = trial.run();
  EXPECT_TRUE(r.completed) << to_string(r.end_reason);
  EXPECT_GE(r.exploration_rate, 97.0);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.time_s, 300.0) << "it must not keep trying the gap";
  for (const Vec2& g : r.goal_points) EXPECT_LT(g.x(), 2.9) << "no goal is ever issued behind the gap";
  // Why it ended: frontiers are left, seen through the gap, and none has a path.
  EXPECT_EQ(r.end_reason, EndReason::UnreachableFrontiers);
  bool behind_gap = false;
  for (const RemainingFrontier& f : r.remaining_frontiers) {
    EXPECT_NE(f.fate, FrontierFate::NotChosen);
    if (f.centroid.x() > 3.1 && (f.fate == FrontierFate::NoPath || f.fate == FrontierFate::GivenUpNoPath))
      behind_gap = true;
  }
  EXPECT_TRUE(behind_gap);
}

TEST(ExplorationTrial, CompletedNeedsTheGroundTruthToAgree) {
  // The same run twice; only the ground-truth bar of "completed" differs. On scenario I a few
  // cells the footprint could reach stay unseen, so with the bar at 100 the run is not completed.
  const LoadedMap map = load_map(data_dir() + "/maps/scenario1.yaml");
  ExplorationConfig config = fast_config();
  const Pose2 start = default_start_pose(map.grid, config, 1);
  const TrialResult normal = ExplorationTrial(map.grid, config, start, 1).run();
  config.loop.completion_min_rate = 100.0;
  const TrialResult strict = ExplorationTrial(map.grid, config, start, 1).run();
  EXPECT_TRUE(normal.completed);
  EXPECT_EQ(strict.end_reason, normal.end_reason);
  EXPECT_DOUBLE_EQ(strict.exploration_rate, normal.exploration_rate);
  ASSERT_LT(strict.exploration_rate, 100.0);
  EXPECT_FALSE(strict.completed);
}

TEST(ExplorationTrial, ReturnToStartDrivesHomeAndReportsTheReturnApart) {
  const Pose2 start{1.0, 2.0, 0.5};
  ExplorationConfig config = fast_config();
  const TrialResult without = ExplorationTrial(two_rooms(), config, start, 1).run();
  config.loop.return_to_start = true;
  ExplorationTrial trial(two_rooms(), config, start, 1);
  const TrialResult& r = trial.run();
  ASSERT_TRUE(r.completed) << to_string(r.end_reason);
  // Exploration itself is the same run, measured the same way.
  EXPECT_DOUBLE_EQ(r.time_s, without.time_s);
  EXPECT_DOUBLE_EQ(r.distance_m, without.distance_m);
  EXPECT_FALSE(without.return_home.attempted);
  ASSERT_TRUE(r.return_home.attempted);
  EXPECT_TRUE(r.return_home.reached);
  EXPECT_LT((trial.pose().position() - start.position()).norm(), config.controller.goal_tolerance + 0.05);
  EXPECT_LT(std::abs(wrap_angle(trial.pose().yaw - start.yaw)), 0.1);
  EXPECT_GT(r.return_home.distance_m, 1.0) << "exploring ends in the far room";
  EXPECT_NEAR(r.distance_m + r.return_home.distance_m, trial.distance(), 1e-9);
  EXPECT_NEAR(r.time_s + r.return_home.time_s, trial.time(), 1e-9);
  EXPECT_EQ(r.collisions, 0);
}

TEST(FailureModes, FreeSpaceTouchingTheMapEdgeIsNotAFrontier) {
  // No outer wall on the right: free cells reach the image edge. Outside the image is solid
  // (treat_unknown_as_solid), so nothing is unknown there and no goal may lie off the map.
  const OccupancyGrid world = make_world(4.0, 3.0, {{0, 0, 4.0, 0.15}, {0, 2.85, 4.0, 3.0}, {0, 0, 0.15, 3.0}}, 0.0);
  ExplorationTrial trial(world, fast_config(), {1.0, 1.5, 0.0}, 1);
  const TrialResult& r = trial.run();
  EXPECT_TRUE(r.completed);
  EXPECT_GE(r.exploration_rate, 97.0);
  for (const Vec2& g : r.goal_points) EXPECT_TRUE(world.geometry.contains(g));
}

TEST(FailureModes, GoalsNeverInsideObstaclesEvenWhenCentroidsAre) {
  // A pillar in the middle of a room: curved frontiers around it have centroids inside it, yet
  // every goal issued lies on a cell the robot centre may occupy in the final map.
  const OccupancyGrid world = make_world(6.0, 6.0, {{2.4, 2.4, 3.6, 3.6}});
  ExplorationTrial trial(world, fast_config(), {0.8, 0.8, 0.0}, 3);
  const TrialResult& r = trial.run();
  EXPECT_TRUE(r.completed);
  EXPECT_GE(r.exploration_rate, 97.0);
  for (const Vec2& g : r.goal_points) {
    EXPECT_FALSE(world.is_occupied(world.geometry.cell_of(g))) << g.transpose();
    EXPECT_FALSE(g.x() > 2.35 && g.x() < 3.65 && g.y() > 2.35 && g.y() < 3.65) << g.transpose();
  }
}

TEST(FailureModes, FirstGoalIsNotTheRobotsOwnPosition) {
  const OccupancyGrid world = make_world(8.0, 8.0, {});
  ExplorationTrial trial(world, fast_config(), {4.0, 4.0, 0.0}, 1);
  while (!trial.goal() && trial.tick()) {
  }
  ASSERT_TRUE(trial.goal());
  EXPECT_GT((*trial.goal() - Vec2(4.0, 4.0)).norm(), 0.5);
}

TEST(FailureModes, VanishingGoalsAreNotBlacklisted) {
  // A long open corridor: the frontier ahead moves with the robot, its goal point with it, and
  // the last one vanishes (the end wall comes into view) while the robot is still metres away; its
  // goal point even ends up in the wall's inflated band. None of that is a failure: nothing may be
  // blacklisted.
  const OccupancyGrid world = make_world(14.0, 2.0, {});
  ExplorationTrial trial(world, fast_config(), {1.0, 1.0, 0.0}, 1);
  const TrialResult& r = trial.run();
  EXPECT_TRUE(r.completed);
  EXPECT_GE(r.exploration_rate, 97.0);
  EXPECT_EQ(r.blacklisted, 0);
  ASSERT_FALSE(r.goal_points.empty());
  EXPECT_GT((r.trajectory.back() - r.goal_points.back()).norm(), 1.0) << "the last goal vanished before arrival";
}

TEST(FailureModes, NoOscillationBetweenTwoFrontiers) {
  // Symmetric corridors left and right of the start: the loop must commit to one side, so the
  // number of goals stays small and no two consecutive goals alternate back and forth.
  const OccupancyGrid world = make_world(16.0, 2.0, {});
  ExplorationTrial trial(world, fast_config(), {8.0, 1.0, 0.0}, 1);
  const TrialResult& r = trial.run();
  EXPECT_TRUE(r.completed);
  EXPECT_GE(r.exploration_rate, 97.0);
  const auto& g = r.goal_points;
  int flips = 0;
  for (std::size_t i = 2; i < g.size(); ++i)
    if ((g[i] - g[i - 2]).norm() < 0.5 && (g[i] - g[i - 1]).norm() > 3.0) ++flips;
  EXPECT_EQ(flips, 0);
  EXPECT_LT(r.goals, 15);
}

// A controller that never moves: the robot is stuck wherever it goes.
class StuckController final : public Controller {
 public:
  std::string name() const override { return "stuck"; }
  void set_path(const Path&) override {}
  ControlOutput compute(const ControlInput&) override { return {}; }
  void reset() override {}
};

// A path follower that turns to face its path and then finds its arc blocked, as Regulated Pure
// Pursuit does where its box does not fit between specks (willow_full): it never drives.
class FacesThenBlocksController final : public Controller {
 public:
  std::string name() const override { return "faces_then_blocks"; }
  void set_path(const Path& path) override { path_ = path; }
  ControlOutput compute(const ControlInput& in) override {
    ControlOutput out;
    if (path_.empty()) return out;
    const Vec2 to = path_.back() - in.pose.position();
    const double error = wrap_angle(std::atan2(to.y(), to.x()) - in.pose.yaw);
    if (std::abs(error) > 0.2) out.command.omega = std::copysign(0.8, error);
    else out.status = ControlOutput::Status::Blocked;
    return out;
  }
  void reset() override { path_.clear(); }

 private:
  Path path_;
};

// Its back to a wall, the robot can neither back up nor drive: each recovery's spin turns it, the
// controller turns it back, and the next recovery begins where the last one did. That one goes
// straight to the escape, which drives it along its path; without escape_repeated_stall the spin
// counts as moving it, the escape never runs, and the robot stays where it stood.
TEST(FailureModes, ARecoveryWhereTheLastOneBeganGoesStraightToTheEscape) {
  const OccupancyGrid world = make_world(6.0, 2.0, {});
  const Pose2 start{0.42, 1.0, 0.0};
  const auto run = [&](bool repeated_stall) {
    ExplorationConfig config = fast_config();
    config.loop.time_limit_s = 120.0;
    config.loop.escape_repeated_stall = repeated_stall;
    ExplorationTrial trial(world, config, start, 1, std::make_unique<FacesThenBlocksController>());
    return trial.run();
  };
  const auto farthest = [&](const TrialResult& r) {
    double d = 0.0;
    for (const Vec2& p : r.trajectory) d = std::max(d, (p - start.position()).norm());
    return d;
  };
  const auto escapes = [](const TrialResult& r) {
    return std::count_if(r.recovery_events.begin(), r.recovery_events.end(),
                         [](const RecoveryEvent& e) { return e.straight_to == "escape"; });
  };
  const TrialResult before = run(false);
  ASSERT_GE(before.recoveries, 2);
  EXPECT_EQ(escapes(before), 0);
  EXPECT_LT(farthest(before), 0.03) << "back-up refused, spin in place: it never left its spot";
  const TrialResult after = run(true);
  ASSERT_GE(after.recoveries, 2);
  EXPECT_EQ(after.recovery_events.front().straight_to, "") << "the first recovery runs the whole sequence";
  EXPECT_GE(escapes(after), 1);
  EXPECT_GT(farthest(after), 0.15) << "the escape drove it along its path (0.25 m of progress asked)";
  const nlohmann::json j =
      nlohmann::json::parse(deterministic_summary_json(after, {"corridor", "fh", "faces_then_blocks", 1, start, 0.0}));
  int reported = 0;
  for (const auto& e : j["why_it_ended"]["recoveries"]) reported += e["straight_to"].get<std::string>() == "escape";
  EXPECT_EQ(reported, escapes(after));
}

TEST(FailureModes, StuckRobotRecoversThenBlacklistsThenEnds) {
  const OccupancyGrid world = two_rooms();
  ExplorationConfig config = fast_config();
  ExplorationTrial trial(world, config, {1.0, 2.0, 0.0}, 1, std::make_unique<StuckController>());
  const TrialResult& r = trial.run();
  EXPECT_GE(r.recoveries, 1) << "the progress monitor triggers recoveries";
  EXPECT_GE(r.blacklisted, 1) << "then the stalled goal is given up";
  EXPECT_LT(r.exploration_rate, 97.0) << "(it could not explore the second room)";
  // The run ends instead of waiting for the time limit, and says honestly that it did not finish.
  EXPECT_EQ(r.end_reason, EndReason::GoalsExhausted);
  EXPECT_FALSE(r.completed);
  EXPECT_LT(r.time_s, config.loop.time_limit_s);
  // Why: every reachable frontier left was given up on as stalled, where the robot stood.
  int stalled = 0;
  for (const RemainingFrontier& f : r.remaining_frontiers) {
    EXPECT_NE(f.fate, FrontierFate::NotChosen) << "a reachable frontier nobody gave up on would have been chosen";
    if (f.fate == FrontierFate::GivenUpStalled) ++stalled;
  }
  EXPECT_GE(stalled, 1);
  ASSERT_EQ(r.give_ups.size(), static_cast<std::size_t>(r.blacklisted));
  EXPECT_EQ(r.give_ups.front().reason, FrontierFate::GivenUpStalled);
  EXPECT_LT((r.give_ups.front().robot - Vec2(1.0, 2.0)).norm(), 0.5) << "only its recoveries moved it";
  ASSERT_EQ(r.recovery_events.size(), static_cast<std::size_t>(r.recoveries));
  EXPECT_FALSE(r.recovery_events.front().start_blocked);
  // summary.json says the same.
  const nlohmann::json j =
      nlohmann::json::parse(deterministic_summary_json(r, {"two_rooms", "fh", "stuck", 1, {1.0, 2.0, 0.0}, 0.0}));
  EXPECT_EQ(j["completed"], false);
  EXPECT_EQ(j["end_reason"], "goals_exhausted");
  const nlohmann::json& why = j["why_it_ended"];
  EXPECT_EQ(why["remaining_frontiers"].size(), r.remaining_frontiers.size());
  // The run is not completed: what it did not see is listed, and adds up to what the rate misses.
  ASSERT_FALSE(r.missed_patches.empty());
  EXPECT_EQ(why["missed_explorable"]["patches"].get<std::size_t>(), r.missed_patches.size());
  EXPECT_NEAR(why["missed_explorable"]["area_m2"].get<double>(),
              (100.0 - r.exploration_rate) / 100.0 * r.explorable_area_m2, 1e-6);
  EXPECT_NEAR(why["missed_explorable"]["unknown_m2"].get<double>() + why["missed_explorable"]["marked_occupied_m2"].get<double>(),
              why["missed_explorable"]["area_m2"].get<double>(), 1e-9);
  EXPECT_EQ(why["remaining_frontiers_by_fate"]["given_up_stalled"], stalled);
  EXPECT_EQ(why["given_up"].size(), r.give_ups.size());
  EXPECT_EQ(why["given_up"][0]["reason"], "given_up_stalled");
  EXPECT_EQ(why["recoveries"].size(), r.recovery_events.size());
  EXPECT_EQ(why["recoveries"][0]["trigger"], "no_progress");
  EXPECT_NE(why["explanation"].get<std::string>().find("not completed"), std::string::npos);
  EXPECT_EQ(j["return_home"]["attempted"], false);
}

// A controller that sends one command whatever it sees: straight ahead at full speed (ramming), or
// a turn on the spot at full rate (a policy dithering by a wall).
class ConstantController final : public Controller {
 public:
  explicit ConstantController(const Twist& command) : command_(command) {}
  std::string name() const override { return "constant"; }
  void set_path(const Path&) override {}
  ControlOutput compute(const ControlInput&) override {
    ControlOutput out;
    out.command = command_;
    return out;
  }
  void reset() override {}

 private:
  Twist command_;
};

const Twist kRam{0.26, 0.0}, kSpin{0.0, 1.82};

TEST(StoppingGuard, NoCommandDrivesTheBoxIntoAWall) {
  const OccupancyGrid world = two_rooms();
  // Rammed at full speed from 1 m, or turned on the spot at full rate 0.22 m from the west wall
  // (the box's corners, 0.208 m out, come within Box2D's 2 cm contact distance of it): without the
  // guard the robot touches the wall, with it the robot stops short.
  const auto run = [&](bool guard, const Pose2& start, std::unique_ptr<Controller> controller) {
    ExplorationConfig config = fast_config();
    config.loop.time_limit_s = 40.0;
    config.loop.stopping_guard = guard;
    ExplorationTrial trial(world, config, start, 1, std::move(controller));
    return trial.run();
  };
  const Pose2 ram_start{1.0, 1.0, M_PI}, spin_start{0.37, 1.0, 0.0};
  EXPECT_GE(run(false, ram_start, std::make_unique<ConstantController>(kRam)).collisions, 1);
  EXPECT_GE(run(false, spin_start, std::make_unique<ConstantController>(kSpin)).collisions, 1);
  const TrialResult rammed = run(true, ram_start, std::make_unique<ConstantController>(kRam));
  EXPECT_EQ(rammed.collisions, 0);
  EXPECT_GT(rammed.stopping_guard_interventions, 0);
  EXPECT_GT(rammed.distance_m, 0.5) << "it drives until the wall is near";
  const TrialResult spun = run(true, spin_start, std::make_unique<ConstantController>(kSpin));
  EXPECT_EQ(spun.collisions, 0);
  EXPECT_GT(spun.stopping_guard_interventions, 0);
}

TEST(TrialReport, EveryCollisionIsRecordedWhereItHappened) {
  const OccupancyGrid world = two_rooms();
  ExplorationConfig config = fast_config();
  config.loop.time_limit_s = 40.0;
  config.loop.stopping_guard = false;  // else the loop brakes before the wall (StoppingGuard above)
  ExplorationTrial trial(world, config, {1.0, 1.0, M_PI}, 1, std::make_unique<ConstantController>(kRam));  // 1 m from the west wall
  const TrialResult& r = trial.run();
  ASSERT_GE(r.collisions, 1) << "driving straight on must hit the wall ahead; " << to_string(r.end_reason) << " " << r.time_s << " s " << r.distance_m << " m";
  ASSERT_EQ(r.collision_events.size(), static_cast<std::size_t>(r.collisions));
  const GridGeometry& g = world.geometry;
  const double touch = config.sim.robot.circumscribed_radius() + g.resolution;
  double previous_t = 0.0;
  for (const CollisionEvent& e : r.collision_events) {
    EXPECT_FALSE(e.dynamic) << "no moving obstacles in this world";
    EXPECT_GT(e.t_s, previous_t);
    previous_t = e.t_s;
    double nearest_wall = 1e9;
    for (std::size_t i = 0; i < world.data.size(); ++i)
      if (world.data[i] == OccupancyGrid::kOccupied)
        nearest_wall = std::min(nearest_wall, (g.center(g.cell(i)) - e.pose.position()).norm());
    EXPECT_LT(nearest_wall, touch) << "collision at (" << e.pose.x << ", " << e.pose.y << ") far from any wall";
  }
  const std::string json = deterministic_summary_json(r, {"two_rooms", "fh", "ramming", 1, {1.0, 2.0, 0.0}, 0.0});
  EXPECT_NE(json.find("\"collision_events\""), std::string::npos);
  EXPECT_NE(json.find("\"with\": \"static\""), std::string::npos);
}

}  // namespace
}  // namespace fhdrl

namespace fhdrl {
namespace {

TEST(FailureModes, PreemptionNeverTradesTwoGoalsForever) {
  // The authors' as-coded score follows the Euclidean distance to a frontier's nearest cell; in
  // scenario II it once made two frontiers win in turn every 18 s for hours. A goal given up for a
  // better one may not come back by preemption within loop.preemption_tabu_s.
  const LoadedMap map = load_map(data_dir() + "/maps/scenario2.yaml");
  ExplorationConfig config;
  config.selector = "fh-as-coded";
  config.loop.time_limit_s = 2400.0;
  ExplorationTrial trial(map.grid, config, default_start_pose(map.grid, config, 1), 1);
  const TrialResult& r = trial.run();
  EXPECT_TRUE(r.completed) << to_string(r.end_reason);
  EXPECT_GE(r.exploration_rate, 97.0);
  EXPECT_LT(r.goals, 80);
}

}  // namespace
}  // namespace fhdrl

namespace fhdrl {
namespace {

TEST(EndReason, NamesAreTheOnesSummaryAndCsvCarry) {
  EXPECT_STREQ(to_string(EndReason::NoFrontiers), "no_frontiers");
  EXPECT_STREQ(to_string(EndReason::TimeLimit), "time_limit");
  EXPECT_STREQ(to_string(EndReason::Running), "running");
  EXPECT_EQ(TrialResult{}.end_reason, EndReason::Running);
}

}  // namespace
}  // namespace fhdrl
