#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/exploration_config.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fhdrl {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("fhdrl_config_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(ExplorationConfig, ShippedDefaultsFileEqualsCompiledDefaults) {
  // configs/default.yaml documents every key; loading it over a config with every field moved
  // away from its default must bring back exactly the compiled defaults.
  const std::string path = std::string(std::getenv("FHDRL_DATA_DIR")) + "/../configs/default.yaml";
  ExplorationConfig shifted;
  shifted.sim.lidar.range_max = 9.0;
  shifted.heuristic.gamma = 0.1;
  shifted.loop.hysteresis = 0.9;
  shifted.inflation.inscribed_radius = 0.3;
  shifted.inflation.inflation_radius = 0.8;
  shifted.frontier.max_wall_contact_fraction = 1.0;
  shifted.selector = "nf";
  shifted.mapper = "octomap";
  shifted.sim.obstacles.motion = DynamicObstaclesConfig::Motion::Patrol;
  shifted.td3.goal_mode = Td3ControllerConfig::GoalMode::Frontier;
  shifted.td3.lookahead = 2.0;
  shifted.td3.safety_filter = false;
  shifted.td3.collision.robot_radius = 0.3;
  const ExplorationConfig loaded = load_exploration_config(path, shifted);
  const ExplorationConfig defaults;
  EXPECT_EQ(loaded.sim.lidar.range_max, defaults.sim.lidar.range_max);
  EXPECT_EQ(loaded.heuristic.gamma, defaults.heuristic.gamma);
  EXPECT_EQ(loaded.heuristic.alpha, defaults.heuristic.alpha);
  EXPECT_EQ(loaded.heuristic.beta, defaults.heuristic.beta);
  EXPECT_EQ(loaded.loop.hysteresis, defaults.loop.hysteresis);
  EXPECT_EQ(loaded.inflation.inscribed_radius, defaults.inflation.inscribed_radius);
  EXPECT_EQ(loaded.inflation.inflation_radius, defaults.inflation.inflation_radius);
  EXPECT_EQ(loaded.frontier.max_wall_contact_fraction, defaults.frontier.max_wall_contact_fraction);
  EXPECT_EQ(loaded.selector, defaults.selector);
  EXPECT_EQ(loaded.mapper, defaults.mapper);
  EXPECT_EQ(loaded.sim.obstacles.motion, defaults.sim.obstacles.motion);
  EXPECT_EQ(loaded.loop.time_limit_s, defaults.loop.time_limit_s);
  EXPECT_EQ(loaded.td3.goal_mode, defaults.td3.goal_mode);
  EXPECT_EQ(loaded.td3.lookahead, defaults.td3.lookahead);
  EXPECT_EQ(loaded.td3.safety_filter, defaults.td3.safety_filter);
  EXPECT_EQ(loaded.td3.collision.robot_radius, defaults.td3.collision.robot_radius);
  EXPECT_EQ(loaded.td3.dynamic_shield.enabled, defaults.td3.dynamic_shield.enabled);
  EXPECT_EQ(loaded.td3.dynamic_shield.horizon_s, defaults.td3.dynamic_shield.horizon_s);
  EXPECT_EQ(loaded.td3.dynamic_shield.margin, defaults.td3.dynamic_shield.margin);
  EXPECT_EQ(loaded.td3.dynamic_shield.reverse_steps, defaults.td3.dynamic_shield.reverse_steps);
  EXPECT_EQ(loaded.td3.dynamic_shield.tracker.max_blob_width, defaults.td3.dynamic_shield.tracker.max_blob_width);
  EXPECT_EQ(loaded.td3.dynamic_shield.tracker.min_speed, defaults.td3.dynamic_shield.tracker.min_speed);
}

TEST(ExplorationConfig, Td3ControllerSection) {
  const std::string good = write_temp("td3.yaml", "td3_controller:\n  goal_mode: frontier\n  safety_radius: 0.25\n");
  const ExplorationConfig c = load_exploration_config(good);
  EXPECT_EQ(c.td3.goal_mode, Td3ControllerConfig::GoalMode::Frontier);
  EXPECT_DOUBLE_EQ(c.td3.collision.robot_radius, 0.25);
  const std::string shield = write_temp("td3_shield.yaml",
                                        "td3_controller:\n  dynamic_shield: false\n  shield_horizon_s: 1.5\n"
                                        "  shield_margin: 0.1\n  shield_reverse_steps: 2\n"
                                        "  tracker_max_blob_width: 0.6\n  tracker_min_speed: 0.1\n");
  const ExplorationConfig s = load_exploration_config(shield);
  EXPECT_FALSE(s.td3.dynamic_shield.enabled);
  EXPECT_DOUBLE_EQ(s.td3.dynamic_shield.horizon_s, 1.5);
  EXPECT_DOUBLE_EQ(s.td3.dynamic_shield.margin, 0.1);
  EXPECT_EQ(s.td3.dynamic_shield.reverse_steps, 2);
  EXPECT_DOUBLE_EQ(s.td3.dynamic_shield.tracker.max_blob_width, 0.6);
  EXPECT_DOUBLE_EQ(s.td3.dynamic_shield.tracker.min_speed, 0.1);
  const std::string no_horizon = write_temp("td3_shield_bad.yaml", "td3_controller:\n  shield_horizon_s: 0\n");
  try {
    load_exploration_config(no_horizon);
    FAIL() << "a zero shield horizon must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("dynamic_shield.horizon_s"), std::string::npos) << e.what();
  }
  const std::string bad = write_temp("td3_bad.yaml", "td3_controller:\n  goal_mode: sideways\n");
  try {
    load_exploration_config(bad);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("td3_controller.goal_mode"), std::string::npos) << e.what();
  }
}

TEST(ExplorationConfig, UnknownKeysAndBadValuesNameFileAndField) {
  const std::string typo = write_temp("typo.yaml", "heuristic:\n  gama: 0.3\n");
  try {
    load_exploration_config(typo);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("heuristic.gama"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(typo), std::string::npos) << e.what();
  }
  const std::string bad = write_temp("bad.yaml", "heuristic:\n  gamma: 1.5\n");
  try {
    load_exploration_config(bad);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("gamma"), std::string::npos) << e.what();
  }
  const std::string wrong_type = write_temp("type.yaml", "lidar:\n  beams: many\n");
  EXPECT_THROW(load_exploration_config(wrong_type), FormatError);
  const std::string malformed = write_temp("malformed.yaml", "lidar: [\n");
  EXPECT_THROW(load_exploration_config(malformed), FormatError);
  EXPECT_THROW(load_exploration_config("/nonexistent/fhdrl.yaml"), FileError);
}

TEST(ExplorationConfig, ControlRateMustDividePhysicsRate) {
  ExplorationConfig c;
  c.loop.control_hz = 30.0;  // 100 Hz physics: 3.33 steps per tick
  EXPECT_THROW(c.validate(), ParameterError);
  c.loop.control_hz = 25.0;
  EXPECT_NO_THROW(c.validate());
}

}  // namespace
}  // namespace fhdrl
