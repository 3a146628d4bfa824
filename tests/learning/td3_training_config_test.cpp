#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/td3_training.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fhdrl {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(Td3TrainingConfig, ShippedConfigLoadsAndValidates) {
  const std::string path = std::string(std::getenv("FHDRL_DATA_DIR")) + "/../configs/td3.yaml";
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
