// evaluate_actor with the dynamic-obstacle shield: a robot that would stand still is hit less
// often when the shield may move it, and without moving obstacles the shield never acts.
#include <fhdrl/control/dynamic_shield.hpp>
#include <fhdrl/learning/nav_env.hpp>
#include <fhdrl/learning/td3_training.hpp>
#include <fhdrl/nn/mlp.hpp>

#include <fhdrl/nn/mlp_io.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fhdrl {
namespace {

// The stand-still policy of `fhdrl_train --eval-baseline stop`: zero weights, a0 = tanh(-20) = -1.
Mlp stop_policy(int obs_dim) {
  Mlp stop({obs_dim, 2}, {Activation::tanh()});
  stop.layer(0).bias(0) = -20.0f;
  return stop;
}

DynamicShield make_shield(const NavEnvConfig& c) {
  return DynamicShield(DynamicShieldConfig{}, command_limits(c.observation));
}

TEST(ShieldedEvaluation, DodgesObstaclesThatWouldHitAStillRobot) {
  NavEnvConfig config;
  config.sim.obstacles.count = 6;
  config.episode_time = 30.0;
  NavEnv env(config);
  Mlp stop = stop_policy(env.obs_dim());
  const EvalResult bare = evaluate_actor(stop, env, 30, 11);
  DynamicShield shield = make_shield(config);
  const EvalResult shielded = evaluate_actor(stop, env, 30, 11, &shield);
  ASSERT_GE(bare.collisions, 5) << "the baseline must be hit often enough for the comparison to mean something";
  EXPECT_LT(shielded.collisions, bare.collisions);
  EXPECT_GT(shielded.shield_interventions, 0);
  EXPECT_TRUE(shielded.shielded);
  EXPECT_FALSE(bare.shielded);
  EXPECT_EQ(bare.shield_interventions, 0);
  EXPECT_EQ(shielded.goals, 0) << "dodging is not driving to the goal";
}

TEST(ShieldedEvaluation, NeverActsWithoutMovingObstacles) {
  NavEnvConfig config;
  config.sim.obstacles.count = 0;
  config.episode_time = 10.0;
  NavEnv env(config);
  Mlp stop = stop_policy(env.obs_dim());
  DynamicShield shield = make_shield(config);
  const EvalResult shielded = evaluate_actor(stop, env, 10, 5, &shield);
  EXPECT_EQ(shielded.shield_interventions, 0) << "walls and boxes are not moving obstacles";
  EXPECT_EQ(shielded.timeouts, 10);
  EXPECT_EQ(shielded.actions, 10 * 50) << "10 s episodes of 0.2 s actions";
}

// A tiny shielded training run: it records the shield in the weights' metadata, and the same
// seed gives the same episodes bit for bit (the shield draws nothing random).
TEST(ShieldedTraining, RecordsTheShieldAndIsDeterministic) {
  const auto run = [](const std::string& name) {
    Td3TrainingConfig c;
    c.env.sim.obstacles.count = 6;
    c.td3.actor_hidden = {16};
    c.td3.critic_hidden = {16};
    c.td3.batch_size = 16;
    c.td3.buffer_capacity = 1000;
    c.total_steps = 300;
    c.start_steps = 100;
    c.eval_every = 0;
    c.eval_episodes = 2;
    c.checkpoint_every = 0;
    c.log_every = 100;
    c.shield = true;
    const std::string out = ::testing::TempDir() + "/" + name + "/actor.safetensors";
    std::ostringstream log;
    train_td3(c, {out, "", "test", nullptr}, log);
    std::ifstream episodes(::testing::TempDir() + "/" + name + "/actor_episodes.csv");
    std::stringstream text;
    text << episodes.rdbuf();
    return std::make_pair(out, text.str());
  };
  const auto [out_a, episodes_a] = run("shielded_a");
  const auto [out_b, episodes_b] = run("shielded_b");
  EXPECT_FALSE(episodes_a.empty());
  EXPECT_EQ(episodes_a, episodes_b);
  const LoadedMlp loaded = load_mlp_with_metadata(out_a);
  EXPECT_EQ(loaded.metadata.count("fhdrl.train.shield"), 1u);
}

}  // namespace
}  // namespace fhdrl
