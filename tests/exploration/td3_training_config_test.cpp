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
                                      "training:\n  eval_dynamic_obstacles: 4\n  total_steps: 1234\n");
  const Td3TrainingConfig c = load_td3_training_config(path);
  EXPECT_TRUE(c.env.observation.closing_rate);
  EXPECT_DOUBLE_EQ(c.env.observation.max_reverse_v, 0.1);
  EXPECT_DOUBLE_EQ(c.env.reward.approach_cost, 0.25);
  EXPECT_EQ(c.env.sim.obstacles.count, 9);
  EXPECT_EQ(c.eval_dynamic_obstacles, 4);
  EXPECT_EQ(c.total_steps, 1234);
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

}  // namespace
}  // namespace fhdrl
