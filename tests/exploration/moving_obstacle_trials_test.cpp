// Whole trials among six moving obstacles (issue 15 section 2's world: the shipped defaults and
// sim.obstacles.count 6, as docs/results/moving_obstacles/acceptance.yaml), each one a run that
// once ended short of "completed".
#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/io/map_io.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_paths.hpp"

namespace fhdrl {
namespace {

using test::data_dir;
using test::shared_maps;

ExplorationConfig six_moving_obstacles() {
  ExplorationConfig config;
  config.selector = "nf";
  config.sim.obstacles.count = 6;
  return config;
}

// The same without making room (loop.make_room), which came later and takes these trials another
// way: the runs below are where each situation arose, kept as they were so that the test still
// meets it.
ExplorationConfig as_found() {
  ExplorationConfig config = six_moving_obstacles();
  config.loop.make_room = false;
  return config;
}

TrialResult run(const OccupancyGrid& world, const ExplorationConfig& config, std::uint64_t seed) {
  ExplorationTrial trial(world, config, default_start_pose(world, config, seed), seed);
  return trial.run();
}

// Scenario III (a maze), seed 1: an obstacle bounces across the one corridor to the last three
// frontiers, nearly square to it, and drifts along it at about a centimetre per second for ten
// minutes; the robot can only wait behind it. Its goals were delayed for moving_obstacle_patience_s
// (300 s), then struck, and the run ended "goals_exhausted" at 99.99 % with the obstacle still in
// the way. Past that patience a goal is delayed again as long as a track seen moving is what
// blocks it, and the run completes once the corridor is clear.
TEST(MovingObstacles, AnObstaclePacingInTheOnlyCorridorIsWaitedFor) {
  const ExplorationConfig config = as_found();
  const TrialResult r = run(load_map(data_dir() + "/maps/scenario3.yaml").grid, config, 1);
  EXPECT_TRUE(r.completed) << to_string(r.end_reason) << " at " << r.exploration_rate << " %";
  EXPECT_GE(r.exploration_rate, 97.0);
  // Some goal was delayed longer than the patience allows a run of delays (give-ups within two
  // delay periods of each other, all delayed): the moving track kept it from being struck.
  const double r2 = config.loop.blacklist_radius_m * config.loop.blacklist_radius_m;
  const double gap = 2.0 * config.loop.moving_obstacle_delay_s + config.loop.moving_obstacle_delay_s;
  double longest_run = 0.0;
  for (std::size_t i = 0; i < r.give_ups.size(); ++i) {
    if (!r.give_ups[i].delayed) continue;
    double last = r.give_ups[i].t_s;
    for (std::size_t j = i + 1; j < r.give_ups.size(); ++j) {
      const GiveUpEvent& e = r.give_ups[j];
      if ((e.goal - r.give_ups[i].goal).squaredNorm() >= r2) continue;
      if (!e.delayed || e.t_s - last > gap) break;
      last = e.t_s;
    }
    longest_run = std::max(longest_run, last - r.give_ups[i].t_s);
  }
  EXPECT_GT(longest_run, config.loop.moving_obstacle_patience_s);
}

// aws_small_house, seed 1 of the shared maps: a frontier runs along the inside of a 10 cm slot
// between two thin walls, whose inner face rays only graze. The robot reaches the frontier's goal,
// the frontier stays, and it is given up as unobservable; nothing else is left. That is as far as
// the sensor can see, so the run is completed (the ground truth agrees: 99.95 % known free), where
// it used to end "goals_exhausted".
TEST(MovingObstacles, AFrontierReachedThatStaysIsAsFarAsTheRobotCanSee) {
  const std::string dir = shared_maps();
  const std::string yaml = dir + "/aws_small_house.yaml";
  if (dir.empty() || !std::filesystem::exists(yaml)) GTEST_SKIP() << "no shared maps at '" << dir << "'";
  const ExplorationConfig config = as_found();
  const TrialResult r = run(load_map(yaml).grid, config, 6);
  EXPECT_EQ(r.end_reason, EndReason::UnobservableFrontiers) << to_string(r.end_reason);
  EXPECT_TRUE(r.completed);
  EXPECT_GE(r.exploration_rate, config.loop.completion_min_rate);
  int unobservable = 0;
  for (const RemainingFrontier& f : r.remaining_frontiers) {
    if (f.fate == FrontierFate::BelowMinimumSize || f.fate == FrontierFate::WallInterior) continue;
    EXPECT_EQ(f.fate, FrontierFate::GivenUpUnobservable) << "at (" << f.centroid.x() << ", " << f.centroid.y() << ")";
    ++unobservable;
  }
  EXPECT_GE(unobservable, 1);
  // "Unobservable" means the robot was there: within the goal tolerance (and a control period's
  // travel) of the goal when it gave up.
  for (const GiveUpEvent& e : r.give_ups) {
    if (e.reason != FrontierFate::GivenUpUnobservable) continue;
    EXPECT_LT((e.robot - e.goal).norm(), config.controller.goal_tolerance + 0.05) << "at t = " << e.t_s;
  }
}

int contacts_with_moving_obstacles(const TrialResult& r) {
  int n = 0;
  for (const CollisionEvent& e : r.collision_events) n += e.dynamic ? 1 : 0;
  return n;
}

// tb3_world, seed 8 of the shared maps: the robot, standing while it waits, has an obstacle
// bouncing between it and a wall, which touches it again every half second (23 contacts with
// moving obstacles in 842 s). Making room (loop.make_room: drive straight away from a tracked blob
// against the robot) lets it out.
TEST(MovingObstacles, MakingRoomLetsOutAnObstacleBouncingAgainstTheRobot) {
  const std::string dir = shared_maps();
  const std::string yaml = dir + "/tb3_world.yaml";
  if (dir.empty() || !std::filesystem::exists(yaml)) GTEST_SKIP() << "no shared maps at '" << dir << "'";
  const OccupancyGrid world = load_map(yaml).grid;
  const TrialResult before = run(world, as_found(), 8);
  const TrialResult after = run(world, six_moving_obstacles(), 8);
  EXPECT_EQ(before.make_room_moves, 0);
  EXPECT_GT(after.make_room_moves, 0);
  EXPECT_TRUE(after.completed) << to_string(after.end_reason);
  for (const CollisionEvent& e : after.collision_events) EXPECT_TRUE(e.dynamic) << "no static contact at t = " << e.t_s;
  EXPECT_LT(2 * contacts_with_moving_obstacles(after), contacts_with_moving_obstacles(before))
      << contacts_with_moving_obstacles(after) << " with, " << contacts_with_moving_obstacles(before) << " without";
}

}  // namespace
}  // namespace fhdrl
