#include <fhdrl/control/td3_controller.hpp>
#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/learning/nav_env.hpp>
#include <fhdrl/learning/td3_training.hpp>
#include <fhdrl/nn/mlp_io.hpp>
#include <fhdrl/planning/inflation.hpp>
#include <fhdrl/sim/simulation.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace fhdrl {
namespace {

NavEnvConfig empty_arena_config() {
  NavEnvConfig c;
  c.min_boxes = c.max_boxes = 0;
  c.max_walls = 0;
  c.sim.obstacles.count = 0;
  return c;
}

// A hand-written goal seeker in action units: turn towards the goal, drive when roughly facing it.
void seek_goal(const float* obs, int sectors, float* action) {
  const float angle = obs[sectors + 1];  // goal bearing / pi, left positive
  action[1] = std::clamp(4.0f * angle, -1.0f, 1.0f);
  action[0] = std::abs(angle) < 0.15f ? 1.0f : -1.0f;
}

TEST(NavEnv, GoalSeekerReachesGoalsInAnEmptyArena) {
  NavEnv env(empty_arena_config());
  const int sectors = env.config().observation.sectors;
  for (std::uint64_t e = 0; e < 5; ++e) {
    const float* obs = env.reset(training_episode_seed(3, e));
    const double d0 = env.goal_distance();
    EXPECT_GE(d0, env.config().goal_min - 0.05);
    EXPECT_LE(d0, env.config().goal_max + 0.05);
    NavStep s;
    float action[2];
    do {
      seek_goal(obs, sectors, action);
      s = env.step(action);
      obs = s.obs;
    } while (s.outcome == EpisodeOutcome::Running);
    EXPECT_EQ(s.outcome, EpisodeOutcome::Goal) << "episode " << e << " start distance " << d0;
    EXPECT_TRUE(s.terminal);
    // 0.26 m/s straight plus at most a half turn at 1.82 rad/s, with slack for acceleration limits.
    EXPECT_LT(env.elapsed(), d0 / 0.26 + M_PI / 1.82 + 3.0);
  }
}

TEST(NavEnv, ClosingRateStartsAtZeroAndSeesTheWallAhead) {
  NavEnvConfig c = empty_arena_config();
  c.observation.closing_rate = true;
  NavEnv env(c);
  const int s = c.observation.sectors;
  ASSERT_EQ(env.obs_dim(), 2 * s + 4);
  for (std::uint64_t e = 0; e < 3; ++e) {
    const float* obs = env.reset(training_episode_seed(5, e));
    for (int k = 0; k < s; ++k) EXPECT_EQ(obs[s + 4 + k], 0.0f) << "a new episode has no history";
    const float straight[2] = {1.0f, 0.0f};
    for (int i = 0; i < 5; ++i) obs = env.step(straight).obs;
    // Driving straight at full speed: the wall ahead (within range) comes nearer, the one behind
    // recedes, each by about 0.26 m/s * 0.2 s = 0.052 m per action = 0.52 closing scales.
    const float ahead = obs[s + 4 + 0];
    const float behind = obs[s + 4 + s / 2];
    if (obs[0] < 0.95f) {
      EXPECT_NEAR(ahead, 0.52f, 0.15f) << "episode " << e;
    }
    if (obs[s / 2] < 0.95f) {
      EXPECT_NEAR(behind, -0.52f, 0.15f) << "episode " << e;
    }
    EXPECT_TRUE(obs[0] < 0.95f || obs[s / 2] < 0.95f) << "an 8 m room has a wall within 3.5 m ahead or behind";
  }
}

TEST(NavEnv, SameSeedGivesTheSameEpisode) {
  NavEnvConfig c;  // boxes, walls and 6 dynamic obstacles
  auto run = [&](std::uint64_t seed) {
    NavEnv env(c);
    std::vector<double> rewards;
    const float* obs = env.reset(seed);
    Rng rng(99);
    for (int i = 0; i < 60; ++i) {
      float action[2] = {static_cast<float>(rng.uniform(-1, 1)), static_cast<float>(rng.uniform(-1, 1))};
      (void)obs;
      const NavStep s = env.step(action);
      rewards.push_back(s.reward);
      obs = s.obs;
      if (s.outcome != EpisodeOutcome::Running) break;
    }
    rewards.push_back(env.goal().x());
    rewards.push_back(env.goal().y());
    return rewards;
  };
  const auto a = run(12345);
  const auto b = run(12345);
  const auto other = run(54321);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
  EXPECT_NE(a, other);
}

TEST(NavEnv, TrainingAndEvaluationSeedsAreDisjoint) {
  for (std::uint64_t i = 0; i < 1000; ++i) {
    EXPECT_EQ(training_episode_seed(1, i) & 1u, 0u);
    EXPECT_EQ(evaluation_episode_seed(1, i) & 1u, 1u);
  }
  EXPECT_NE(training_episode_seed(1, 0), training_episode_seed(1, 1));
  EXPECT_NE(training_episode_seed(1, 0), training_episode_seed(2, 0));
}

TEST(NavEnv, ArenaIsWalledAndStartsAreFree) {
  NavEnvConfig c;
  Rng rng(5);
  const OccupancyGrid arena = make_arena(c, rng);
  const int n = static_cast<int>(std::lround(c.arena_size / c.resolution)) + 2;
  ASSERT_EQ(arena.width(), n);
  for (int i = 0; i < n; ++i) {
    EXPECT_TRUE(arena.is_occupied({i, 0}));
    EXPECT_TRUE(arena.is_occupied({0, i}));
    EXPECT_TRUE(arena.is_occupied({i, n - 1}));
    EXPECT_TRUE(arena.is_occupied({n - 1, i}));
  }
  NavEnv env(c);
  env.reset(7);
  EXPECT_FALSE(env.simulation().in_contact());
}

TEST(NavEnv, DrivingIntoAWallEndsInACollision) {
  NavEnv env(empty_arena_config());
  env.reset(training_episode_seed(4, 0));
  const float forward[2] = {1.0f, 0.0f};
  NavStep s;
  int steps = 0;
  do {
    s = env.step(forward);
    ++steps;
  } while (s.outcome == EpisodeOutcome::Running && steps < 1000);
  // Straight ahead in a closed room ends at a wall unless the goal happens to lie on the way.
  EXPECT_TRUE(s.outcome == EpisodeOutcome::Collision || s.outcome == EpisodeOutcome::Goal);
  if (s.outcome == EpisodeOutcome::Collision) {
    EXPECT_TRUE(s.terminal);
    EXPECT_DOUBLE_EQ(s.reward, env.config().reward.collision_penalty);
  }
}

// Reward terms by hand.
TEST(Reward, PaperAlgorithm2Terms) {
  RewardConfig c;
  c.kind = RewardKind::Paper;
  c.paper_scale = 1.0;
  RewardInputs in;
  in.goal_angle = -0.5;
  in.omega = 1.0;
  in.initial_distance = 3.0;
  in.distance = 2.0;
  in.min_range = 1.0;
  in.collision_range = 0.22;
  // -|-0.5| - 1^2 + 2*3/(3+2-1) = -0.5 - 1 + 1.5 = 0
  EXPECT_NEAR(compute_reward(c, in), 0.0, 1e-12);
  in.min_range = 0.3;  // < 1.5 * 0.22 = 0.33
  EXPECT_NEAR(compute_reward(c, in), -50.0, 1e-12);
  in.min_range = 1.0;
  in.initial_distance = 0.5;
  in.distance = 0.2;  // denominator 0.5 + 0.2 - 1 < 0: guarded at 0.1 -> 2*0.5/0.1 = 10
  EXPECT_NEAR(compute_reward(c, in), -0.5 - 1.0 + 10.0, 1e-12);
  in.reached = true;
  EXPECT_DOUBLE_EQ(compute_reward(c, in), 5000.0);
  in.collided = true;
  EXPECT_DOUBLE_EQ(compute_reward(c, in), -2000.0);
  c.paper_scale = 0.02;
  EXPECT_DOUBLE_EQ(compute_reward(c, in), -40.0);
}

TEST(Reward, ProgressTerms) {
  RewardConfig c;  // progress: 10 per m, 0.1 turn, 0.05 time, 1.0 proximity below 0.5 m
  RewardInputs in;
  in.previous_distance = 2.0;
  in.distance = 1.95;
  in.omega = 0.91;  // half of max_omega
  in.max_omega = 1.82;
  in.min_range = 2.0;
  EXPECT_NEAR(compute_reward(c, in), 10 * 0.05 - 0.1 * 0.5 - 0.05, 1e-12);
  in.min_range = 0.3;  // (0.5 - 0.3) / 0.5 = 0.4
  EXPECT_NEAR(compute_reward(c, in), 10 * 0.05 - 0.1 * 0.5 - 0.05 - 0.4, 1e-12);
  in.reached = true;
  EXPECT_DOUBLE_EQ(compute_reward(c, in), c.goal_reward);
  in.collided = true;
  EXPECT_DOUBLE_EQ(compute_reward(c, in), c.collision_penalty);
  in.collided = in.reached = false;
  in.min_range = 2.0;
  in.approach = 0.6;
  c.approach_cost = 0.5;
  EXPECT_NEAR(compute_reward(c, in), 10 * 0.05 - 0.1 * 0.5 - 0.05 - 0.5 * 0.6, 1e-12);
}

TEST(NavEnv, ApproachCostGrowsAsAWallComesNearFast) {
  // Full speed straight on: once a wall is within approach_range, closing at ~0.26 m/s of 0.5,
  // the approach term is about 0.52 * (1 - range); standing still it is 0.
  NavEnvConfig c = empty_arena_config();
  c.reward.approach_cost = 1.0;
  c.reward.proximity_cost = 0.0;
  c.reward.turn_cost = c.reward.time_cost = c.reward.progress_gain = 0.0;
  NavEnv env(c);
  const float forward[2] = {1.0f, 0.0f};
  const float stop[2] = {-1.0f, 0.0f};
  bool saw_cost = false;
  for (std::uint64_t e = 0; e < 4 && !saw_cost; ++e) {
    env.reset(training_episode_seed(4, e));
    NavStep s = env.step(stop);
    EXPECT_DOUBLE_EQ(s.reward, 0.0) << "nothing moves: no approach";
    for (int i = 0; i < 200 && s.outcome == EpisodeOutcome::Running; ++i) {
      s = env.step(forward);
      if (s.outcome != EpisodeOutcome::Running) break;
      const double ahead = s.obs[0] * c.observation.range_max;  // sector 0: straight ahead
      EXPECT_LE(s.reward, 1e-12);
      if (ahead < 0.7 && ahead > 0.3) {
        saw_cost = true;
        EXPECT_NEAR(-s.reward, 0.26 / 0.5 * (1.0 - ahead), 0.12) << "wall " << ahead << " m ahead";
      }
    }
  }
  EXPECT_TRUE(saw_cost) << "no episode drove at a wall";
}

TEST(Reward, DrlNavTerms) {
  RewardConfig c;
  c.kind = RewardKind::DrlNav;
  RewardInputs in;
  in.v = 0.13;
  in.max_v = 0.26;
  in.omega = -1.82;
  in.max_omega = 1.82;
  in.min_range = 0.6;
  EXPECT_NEAR(compute_reward(c, in), 0.25 - 0.5 - 0.2, 1e-12);
  in.reached = true;
  EXPECT_DOUBLE_EQ(compute_reward(c, in), 100.0);
}

TEST(NavEnvConfig, ValidateNamesTheField) {
  NavEnvConfig c;
  c.goal_max = 0.5;  // below goal_min
  try {
    c.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "env.goal_max");
  }
  EXPECT_THROW(parse_reward_kind("fast", "reward.kind"), ParameterError);
}

}  // namespace
}  // namespace fhdrl
