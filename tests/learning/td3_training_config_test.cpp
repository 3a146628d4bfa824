#include <fhdrl/core/error.hpp>
#include <fhdrl/learning/td3_training.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_paths.hpp"

namespace fhdrl {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(Td3TrainingConfig, ShippedConfigLoadsAndValidates) {
  const std::string path = test::data_dir() + "/../configs/td3.yaml";
  const Td3TrainingConfig c = load_td3_training_config(path);
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.env.observation.sectors, 24);
  EXPECT_GE(c.env.sim.obstacles.count, 6) << "the paper trains among 6 dynamic obstacles";
  EXPECT_EQ(c.env.reward.kind, RewardKind::Progress);
}

TEST(Td3TrainingConfig, KeysReachTheirFields) {
  const std::string path = write_temp("td3_keys.yaml",
                                      "observation:\n  closing_rate: true\n  max_reverse_v: 0.1\n"
                                      "reward:\n  approach_cost: 0.25\n"
                                      "obstacles:\n  count: 9\n"
                                      "training:\n  eval_dynamic_obstacles: 4\n  total_steps: 1234\n"
                                      "  shield: true\n");
  const Td3TrainingConfig c = load_td3_training_config(path);
  EXPECT_TRUE(c.env.observation.closing_rate);
  EXPECT_DOUBLE_EQ(c.env.observation.max_reverse_v, 0.1);
  EXPECT_DOUBLE_EQ(c.env.reward.approach_cost, 0.25);
  EXPECT_EQ(c.env.sim.obstacles.count, 9);
  EXPECT_EQ(c.eval_dynamic_obstacles, 4);
  EXPECT_EQ(c.total_steps, 1234);
  EXPECT_TRUE(c.shield);
  EXPECT_FALSE(Td3TrainingConfig{}.shield) << "training is unshielded unless asked";
}

TEST(Td3TrainingConfig, ErrorsNameTheFileAndTheKey) {
  const std::string typo = write_temp("td3_typo.yaml", "reward:\n  aproach_cost: 0.5\n");
  try {
    load_td3_training_config(typo);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("reward.aproach_cost"), std::string::npos) << e.what();
    EXPECT_EQ(e.path(), typo);
  }
  const std::string bad = write_temp("td3_bad.yaml", "training:\n  eval_dynamic_obstacles: -3\n");
  EXPECT_THROW(load_td3_training_config(bad).validate(), Error);
  const std::string type = write_temp("td3_type.yaml", "observation:\n  closing_rate: sometimes\n");
  EXPECT_THROW(load_td3_training_config(type), FormatError);
  EXPECT_THROW(load_td3_training_config("/nonexistent/td3.yaml"), FileError);
}

// configs/td3.yaml states every key of the loader, and every value is the compiled default except
// the file's lines marked "override": adding a field without a key, dropping a key from the file or
// changing a default without the file fails here.
Td3TrainingConfig shipped_td3_yaml_expected() {
  Td3TrainingConfig c;
  c.td3.actor_hidden = {128, 128};
  c.td3.critic_hidden = {128, 128};
  c.td3.tau = 0.005f;
  c.td3.batch_size = 128;
  c.noise.sigma_start = 0.6;
  c.noise.decay_steps = 120000;
  c.total_steps = 300000;
  c.curriculum_steps = 80000;
  c.eval_every = 15000;
  c.eval_episodes = 50;
  c.checkpoint_every = 15000;
  c.log_every = 2500;
  return c;
}

TEST(Td3TrainingConfig, ShippedConfigStatesEveryKeyWithItsDefaultOrADocumentedOverride) {
  const std::string path = test::data_dir() + "/../configs/td3.yaml";
  const auto expected = td3_training_config_fields(shipped_td3_yaml_expected());
  std::vector<std::string> names;
  for (const auto& [name, value] : expected) names.push_back(name);
  EXPECT_EQ(yaml_keys_in(path), names) << "configs/td3.yaml must list every key, in the loader's order";
  const auto loaded = td3_training_config_fields(load_td3_training_config(path));
  ASSERT_EQ(loaded.size(), expected.size());
  for (std::size_t i = 0; i < loaded.size(); ++i) EXPECT_EQ(loaded[i], expected[i]) << loaded[i].first;
}

TEST(Td3TrainingConfig, EveryListedKeyIsReadByTheLoader) {
  // Write every field with a changed value, read it back: the table cannot list a key it does not read.
  Td3TrainingConfig changed;
  changed.env.arena_size = 7.5;
  changed.env.sim.lidar.noise_stddev = 0.01;
  changed.env.sim.lidar.dropout = 0.05;
  changed.env.sim.robot.max_accel_v = 2.0;
  changed.env.sim.obstacles.shape = DynamicObstaclesConfig::Shape::Box;
  changed.env.reward.kind = RewardKind::DrlNav;
  changed.env.reward.paper_denominator_min = 0.2;
  changed.td3.actor_hidden = {8, 4};
  changed.seed = 42;
  std::string yaml, section;
  for (const auto& [name, value] : td3_training_config_fields(changed)) {
    const std::string s = name.substr(0, name.find('.'));
    if (s != section) yaml += (section = s) + ":\n";
    yaml += "  " + name.substr(name.find('.') + 1) + ": " + value + "\n";
  }
  const Td3TrainingConfig back = load_td3_training_config(write_temp("td3_all_keys.yaml", yaml));
  EXPECT_EQ(td3_training_config_fields(back), td3_training_config_fields(changed));
  EXPECT_DOUBLE_EQ(back.env.sim.lidar.dropout, 0.05);
  EXPECT_EQ(back.env.sim.obstacles.shape, DynamicObstaclesConfig::Shape::Box);
}

TEST(Td3TrainingConfig, LoaderValidates) {
  const std::string bad = write_temp("td3_invalid.yaml", "training:\n  eval_episodes: 0\n");
  try {
    load_td3_training_config(bad);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("training.eval_episodes"), std::string::npos) << e.what();
  }
}

TEST(EvalResult, WilsonIntervalByHand) {
  // 20 of 200: p = 0.1, z = 1.96: centre (0.1 + 3.8416/400) / (1 + 3.8416/200) = 0.107534...,
  // half 1.96/1.019208 * sqrt(0.09/200 + 3.8416/160000) = 0.041870...
  const auto [lo, hi] = wilson_interval(20, 200);
  EXPECT_NEAR(lo, 0.107534 - 0.041870, 2e-5);
  EXPECT_NEAR(hi, 0.107534 + 0.041870, 2e-5);
  const auto [zlo, zhi] = wilson_interval(0, 200);
  EXPECT_DOUBLE_EQ(zlo, 0.0);
  EXPECT_NEAR(zhi, 3.8416 / 203.8416, 1e-9);  // (z^2/2n)/(1+z^2/n) * 2
  EvalResult r;
  r.episodes = 200;
  r.collisions = 20;
  EXPECT_NE(r.to_json().find("\"collision_ci95\""), std::string::npos);
}

}  // namespace
}  // namespace fhdrl

namespace fhdrl {
namespace {

TEST(Td3TrainingConfig, RefusesWhatTheMachineCannotHoldBeforeAllocating) {
  // 1e11 transitions of 2 x 28 + 4 floats are 24 TB; a 2e9-wide layer is ~1 TB of network state.
  Td3TrainingConfig huge_buffer;
  huge_buffer.td3.buffer_capacity = 100'000'000'000ULL;
  try {
    huge_buffer.validate();
    FAIL() << "a 24 TB replay buffer was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "td3.buffer_capacity");
    EXPECT_NE(std::string(e.what()).find("GB"), std::string::npos) << e.what();
  }
  Td3TrainingConfig huge_net;
  huge_net.td3.actor_hidden = {2'000'000'000};
  try {
    huge_net.validate();
    FAIL() << "a 1 TB actor was accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("actor_hidden"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(Td3TrainingConfig{}.validate());  // the shipped sizes fit anywhere
}

}  // namespace
}  // namespace fhdrl
