// Runs the built fhdrl_train: its --eval JSON, the stand-still baseline, and its errors.
#include "apps/app_runner.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

test::AppRun run(const std::string& args) { return test::run_app("fhdrl_train", args); }

std::string shipped_weights() {
  return test::data_dir() + "/../weights/td3_actor.safetensors";
}

TEST(TrainApp, EvalPrintsOneJsonLineWithTheAcceptanceFields) {
  const test::AppRun r = run("--eval " + shipped_weights() + " --episodes 4 --dynamic-obstacles 0 --seed 3");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j.at("episodes"), 4);
  for (const char* key : {"success_rate", "collision_rate", "timeout_rate", "mean_time_s"}) EXPECT_TRUE(j.contains(key)) << key;
  const int goals = j.at("goals"), collisions = j.at("collisions"), timeouts = j.at("timeouts");
  EXPECT_EQ(goals + collisions + timeouts, 4) << "every episode ends one way";
  EXPECT_DOUBLE_EQ(j.at("success_rate").get<double>(), goals / 4.0);
  // By default the controller's dynamic-obstacle shield is on, and the bare actor's figures of the
  // same episodes come along; --no-shield prints those alone.
  EXPECT_TRUE(j.at("shield").get<bool>());
  ASSERT_TRUE(j.contains("actor_only"));
  EXPECT_FALSE(j.at("actor_only").at("shield").get<bool>());
  EXPECT_EQ(j.at("actor_only").at("episodes"), 4);
  const test::AppRun bare = run("--eval " + shipped_weights() + " --episodes 4 --dynamic-obstacles 0 --seed 3 --no-shield");
  ASSERT_EQ(bare.status, 0) << bare.output;
  const auto b = nlohmann::json::parse(bare.output);
  EXPECT_FALSE(b.at("shield").get<bool>());
  EXPECT_FALSE(b.contains("actor_only"));
  EXPECT_EQ(b.at("goals"), j.at("actor_only").at("goals"));
}

TEST(TrainApp, StandStillBaselineTimesOutWithoutObstaclesAndIsHitAmongThem) {
  test::AppRun r = run("--eval-baseline stop --episodes 6 --dynamic-obstacles 0");
  ASSERT_EQ(r.status, 0) << r.output;
  auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j.at("timeouts"), 6) << "a robot that never moves in a static arena neither arrives nor hits";
  EXPECT_EQ(j.at("collisions"), 0);
  r = run("--eval-baseline stop --episodes 40 --dynamic-obstacles 6");
  ASSERT_EQ(r.status, 0) << r.output;
  j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j.at("goals"), 0);
  EXPECT_GT(j.at("collisions").get<int>(), 0) << "six bouncing obstacles find a still robot within 60 s";
}

TEST(TrainApp, CorruptWeightsAndBadOptionsFailNamingTheProblem) {
  const std::string bad = (fs::path(::testing::TempDir()) / "corrupt.safetensors").string();
  std::ofstream(bad) << "this is not a safetensors file";
  test::AppRun r = run("--eval " + bad);
  EXPECT_EQ(r.status, 1) << "bad input exits 1";
  EXPECT_NE(r.output.find("corrupt.safetensors"), std::string::npos) << r.output;
  r = run("--eval-baseline sideways");
  EXPECT_EQ(r.status, 1);
  r = run("--eval " + shipped_weights() + " --lidar-noise 2");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("--lidar-noise"), std::string::npos) << r.output;
  r = run("--steps 10");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  const std::string typo = (fs::path(::testing::TempDir()) / "typo_td3.yaml").string();
  std::ofstream(typo) << "training:\n  total_stepz: 10\n";
  r = run("--config " + typo + " --out " + (fs::path(::testing::TempDir()) / "typo.safetensors").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("training.total_stepz"), std::string::npos) << r.output;
  r = run("--resume " + (fs::path(::testing::TempDir()) / "no_such_checkpoint").string() + " --out " +
          (fs::path(::testing::TempDir()) / "resumed.safetensors").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("no_such_checkpoint"), std::string::npos) << r.output;
}

TEST(TrainApp, OverridesAreValidatedWithTheConfig) {
  // --steps 0 and -1 used to start a 300 000-step run; NaN noise was accepted; --eval skipped validation.
  const std::pair<std::string, std::string> cases[] = {
      {"--steps 0 --out /tmp/fhdrl_train_bad/a.safetensors", "training.total_steps"},
      {"--steps -1 --out /tmp/fhdrl_train_bad/a.safetensors", "training.total_steps"},
      {"--lidar-noise nan --out /tmp/fhdrl_train_bad/a.safetensors", "lidar.noise_stddev"},
      {"--eval --episodes 2 --lidar-noise nan", "lidar.noise_stddev"},
  };
  for (const auto& [args, field] : cases) {
    const test::AppRun r = run(args);
    EXPECT_EQ(r.status, 1) << args << ": " << r.output;
    EXPECT_NE(r.output.find(field), std::string::npos) << args << ": " << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists("/tmp/fhdrl_train_bad/a.safetensors"));
  // An --out under a file or an unwritable place is bad input naming the path, not an internal error.
  const std::string file = ::testing::TempDir() + "/fhdrl_train_not_a_folder";
  std::ofstream(file) << "x";
  const test::AppRun under_file = run("--steps 10 --out " + file + "/a.safetensors");
  EXPECT_EQ(under_file.status, 1) << under_file.output;
  EXPECT_NE(under_file.output.find(file), std::string::npos) << under_file.output;
  const test::AppRun under_proc = run("--steps 10 --out /proc/fhdrl_no/a.safetensors");
  EXPECT_EQ(under_proc.status, 1) << under_proc.output;
  EXPECT_NE(under_proc.output.find("/proc/fhdrl_no"), std::string::npos) << under_proc.output;
}

TEST(TrainApp, HelpEndsWithTheExitCodes) {
  const test::AppRun r = run("--help");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("Exit status: 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 internal error"), std::string::npos) << r.output;
  // The examples stay in front of it (app::run used to replace the footer that held them).
  EXPECT_NE(r.output.find("Examples:\n  fhdrl_train --config configs/td3.yaml"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Exit status: 0"), r.output.rfind("Exit status: 0")) << "once";
}

}  // namespace
}  // namespace fhdrl
