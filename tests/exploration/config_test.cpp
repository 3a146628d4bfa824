#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/exploration_config.hpp>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <utility>

#include "test_paths.hpp"

namespace fhdrl {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("fhdrl_config_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

// Every scalar of a YAML mapping under its dotted path: {a: {b: 1}} -> "a.b" = "1".
void flatten(const YAML::Node& node, const std::string& prefix, std::map<std::string, std::string>& out) {
  for (const auto& entry : node) {
    const std::string key = prefix + entry.first.as<std::string>();
    if (entry.second.IsMap()) {
      flatten(entry.second, key + ".", out);
    } else {
      out[key] = entry.second.as<std::string>();
    }
  }
}

TEST(ExplorationConfig, ShippedDefaultsFileStatesEveryFieldAtItsCompiledDefault) {
  const std::string path = test::data_dir() + "/../configs/default.yaml";
  std::map<std::string, std::string> in_file;
  flatten(YAML::LoadFile(path), "", in_file);
  const auto compiled = exploration_config_fields(ExplorationConfig{});
  const auto loaded = exploration_config_fields(load_exploration_config(path));
  ASSERT_EQ(loaded.size(), compiled.size());
  for (std::size_t i = 0; i < compiled.size(); ++i) {
    const auto& [key, value] = compiled[i];
    EXPECT_TRUE(in_file.count(key)) << "configs/default.yaml does not state " << key;
    EXPECT_EQ(loaded[i].first, key);
    EXPECT_EQ(loaded[i].second, value) << key << " in configs/default.yaml differs from the compiled default";
  }
  EXPECT_EQ(in_file.size(), compiled.size()) << "the file states a key twice or a key that is no field";
}

TEST(ExplorationConfig, EveryFieldHasItsOwnKey) {
  // Each key, written alone with another value, changes exactly one field: a key wired to the
  // wrong field, to two, or to none fails here.
  const auto defaults = exploration_config_fields(ExplorationConfig{});
  int moved = 0;
  for (const auto& [key, value] : defaults) {
    // The numbers become other numbers, the flags flip; names (enums, backends) stay.
    std::string other = value == "true" ? "false" : value == "false" ? "true" : "";
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    const bool integer = value.find_first_not_of("-0123456789") == std::string::npos;
    if (other.empty() && end && *end == '\0' && !value.empty())
      other = integer ? std::to_string(std::stol(value) + 1) : std::to_string(number + 1.0);
    if (other.empty()) continue;
    const std::string one = write_temp("one_key.yaml", "");
    // One key at a time: nested keys become nested mappings.
    std::string yaml, indent;
    std::string rest = key;
    for (std::size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1)) {
      yaml += indent + rest.substr(0, dot) + ":\n";
      indent += "  ";
    }
    yaml += indent + rest + ": " + other + "\n";
    std::ofstream(one) << yaml;
    ExplorationConfig changed;
    try {
      changed = read_exploration_keys(one);
    } catch (const Error& e) {
      FAIL() << key << ": " << e.what();
    }
    const auto after = exploration_config_fields(changed);
    int differing = 0;
    for (std::size_t i = 0; i < after.size(); ++i) differing += after[i].second != defaults[i].second;
    EXPECT_EQ(differing, 1) << key << " changed " << differing << " fields";
    ++moved;
  }
  EXPECT_GT(moved, 100);
}

TEST(ExplorationConfig, TheMappersNoiseModelFollowsTheLidarUnlessStated) {
  const ExplorationConfig noisy = load_exploration_config(write_temp("noisy.yaml", "lidar:\n  noise_stddev: 0.02\n"));
  EXPECT_DOUBLE_EQ(noisy.mapping.range_noise_stddev, 0.02);
  const ExplorationConfig exact =
      load_exploration_config(write_temp("exact.yaml", "lidar:\n  noise_stddev: 0.02\nmapping:\n  range_noise_stddev: 0.0\n"));
  EXPECT_DOUBLE_EQ(exact.mapping.range_noise_stddev, 0.0);
  EXPECT_DOUBLE_EQ(load_exploration_config(write_temp("plain.yaml", "loop:\n  control_hz: 10.0\n")).mapping.range_noise_stddev,
                   0.0);
}

TEST(ExplorationConfig, TheRobotFillsWhatItImpliesAndPartsMustAgree) {
  const ExplorationConfig big = load_exploration_config(write_temp("big.yaml", "robot:\n  footprint_radius: 0.3\n  max_v: 0.5\n"));
  EXPECT_DOUBLE_EQ(big.inflation.inscribed_radius, 0.3);
  EXPECT_DOUBLE_EQ(big.controller.inscribed_radius, 0.3);
  EXPECT_DOUBLE_EQ(big.controller.collision.robot_radius, 0.3);
  EXPECT_DOUBLE_EQ(big.td3.collision.robot_radius, 0.3 + kTd3SafetyRadiusMargin);
  EXPECT_DOUBLE_EQ(big.td3.dynamic_shield.robot_radius, 0.3);
  EXPECT_DOUBLE_EQ(big.controller.max_linear_vel, 0.5);
  // Changing the inflation alone carries over to the controller's copy of it.
  const ExplorationConfig steep = load_exploration_config(write_temp("steep.yaml", "inflation:\n  cost_scaling_factor: 5.0\n"));
  EXPECT_DOUBLE_EQ(steep.controller.inflation_cost_scaling_factor, 5.0);
  // Stating both, differently, is refused with both names.
  const std::string clash = write_temp("clash.yaml", "inflation:\n  cost_scaling_factor: 5.0\ncontroller:\n  inflation_cost_scaling_factor: 3.0\n");
  try {
    load_exploration_config(clash);
    FAIL() << "disagreeing cost scaling factors must be refused";
  } catch (const FormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("controller.inflation_cost_scaling_factor"), std::string::npos) << what;
    EXPECT_NE(what.find("inflation.cost_scaling_factor"), std::string::npos) << what;
    EXPECT_NE(what.find("clash.yaml"), std::string::npos) << what;
  }
  ExplorationConfig fast;
  fast.controller.max_linear_vel = 0.4;
  try {
    fast.validate();
    FAIL() << "a controller faster than the robot must be refused";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.max_v"), std::string::npos) << e.what();
  }
  ExplorationConfig thin;
  thin.sim.robot.footprint_radius = 0.15;  // smaller than the 0.281 x 0.306 box
  EXPECT_THROW(thin.sim.robot.validate(), ParameterError);
}

TEST(ExplorationConfig, HostileValuesAreRefusedNamingFileAndField) {
  // Each of these used to hang (iterations, control rate), overflow (robot size), "complete" a run
  // at 22 % (goal tolerance) or end in an unexpected error without the file's name.
  const std::pair<std::string, std::string> cases[] = {
      {"sim:\n  velocity_iterations: 1000000000\n", "sim.velocity_iterations"},
      {"loop:\n  control_hz: 1e-9\n", "loop.control_hz"},
      {"controller:\n  goal_tolerance: 1e308\n", "controller.goal_tolerance"},
      {"robot:\n  width: 1e308\n", "robot.width"},
      {"loop:\n  make_room_speed: 0\n", "loop.make_room_speed"},
      {"loop:\n  make_room_gap_m: .nan\n", "loop.make_room_gap_m"},
      {"? [a, b]\n: 1\n", "keys must be plain names"},
      {"heuristic:\n  ? [alpha]\n  : 1\n", "keys must be plain names"},
  };
  int k = 0;
  for (const auto& [yaml, field] : cases) {
    const std::string path = write_temp("hostile" + std::to_string(k++) + ".yaml", yaml);
    try {
      load_exploration_config(path);
      ADD_FAILURE() << yaml << " was accepted";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  const auto dir = std::filesystem::temp_directory_path() / "fhdrl_config_test_a_folder.yaml";
  std::filesystem::create_directories(dir);
  try {
    load_exploration_config(dir.string());
    ADD_FAILURE() << "a folder was read as a config";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

TEST(ExplorationConfig, AnUnclosedQuoteIsRefusedNamingTheFileAndLine) {
  // yaml-cpp alone reads a quote left open as a scalar holding the rest of the file: `selector: "fh`
  // loaded as the selector "fh " (or swallowed every section after it).
  const std::pair<std::string, std::string> cases[] = {
      {"heuristic:\n  selector: \"fh\n", "line 2"},
      {"mapping:\n  backend: logodds\nheuristic:\n  selector: 'fh\n", "line 4"},
      {"heuristic:\n  selector: \"fh\nloop:\n  control_hz: 10\n", "line 2"},
      {"heuristic: {alpha: 1.6}\nlidar:\n  frame: \"a\\\"\n", "line 3"},  // the only closing quote is escaped
      {"heuristic:\n  selector: 'it''s\n", "line 2"},                       // so is this one
  };
  int k = 0;
  for (const auto& [yaml, line] : cases) {
    const std::string path = write_temp("unclosed" + std::to_string(k++) + ".yaml", yaml);
    try {
      load_exploration_config(path);
      ADD_FAILURE() << yaml << " was accepted";
    } catch (const FormatError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(line), std::string::npos) << what;
      EXPECT_NE(what.find("never closed"), std::string::npos) << what;
    }
  }
  // Closed quotes of both kinds, escapes and quotes inside plain scalars still load.
  const std::string good = write_temp("quoted.yaml", "mapping:\n  backend: 'logodds'\n"
                                                     "heuristic: {\"alpha\": 1.5, 'beta': 4.0, selector: \"nf\"}  # it's \"fine\"\n");
  const ExplorationConfig c = load_exploration_config(good);
  EXPECT_EQ(c.selector, "nf");
  EXPECT_DOUBLE_EQ(c.heuristic.alpha, 1.5);
  EXPECT_DOUBLE_EQ(c.heuristic.beta, 4.0);
}

TEST(ExplorationConfig, Td3ControllerSection) {
  const std::string good = write_temp("td3.yaml", "td3_controller:\n  goal_mode: frontier\n  collision:\n    robot_radius: 0.25\n");
  const ExplorationConfig c = load_exploration_config(good);
  EXPECT_EQ(c.td3.goal_mode, Td3ControllerConfig::GoalMode::Frontier);
  EXPECT_DOUBLE_EQ(c.td3.collision.robot_radius, 0.25);
  const std::string shield = write_temp("td3_shield.yaml",
                                        "td3_controller:\n  dynamic_shield:\n    enabled: false\n    horizon_s: 1.5\n"
                                        "    margin: 0.1\n    reverse_steps: 2\n"
                                        "    tracker: {max_blob_width: 0.6, min_speed: 0.1}\n");
  const ExplorationConfig s = load_exploration_config(shield);
  EXPECT_FALSE(s.td3.dynamic_shield.enabled);
  EXPECT_DOUBLE_EQ(s.td3.dynamic_shield.horizon_s, 1.5);
  EXPECT_DOUBLE_EQ(s.td3.dynamic_shield.margin, 0.1);
  EXPECT_EQ(s.td3.dynamic_shield.reverse_steps, 2);
  EXPECT_DOUBLE_EQ(s.td3.dynamic_shield.tracker.max_blob_width, 0.6);
  EXPECT_DOUBLE_EQ(s.td3.dynamic_shield.tracker.min_speed, 0.1);
  const std::string no_horizon = write_temp("td3_shield_bad.yaml", "td3_controller:\n  dynamic_shield: {horizon_s: 0}\n");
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
