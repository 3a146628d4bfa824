// Runs the built fhdrl_train: its --eval JSON, the stand-still baseline, and its errors.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

std::string binary() {
  if (const char* dir = std::getenv("FHDRL_BIN_DIR")) return std::string(dir) + "/fhdrl_train";
  return (fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "fhdrl_train").string();
}

struct AppRun {
  int rc = -1;
  std::string out;  // stdout and stderr
};

AppRun run(const std::string& args) {
  AppRun r;
  FILE* p = ::popen((binary() + " " + args + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string shipped_weights() {
  const char* data = std::getenv("FHDRL_DATA_DIR");
  return std::string(data ? data : "data") + "/../weights/td3_actor.safetensors";
}

TEST(TrainApp, EvalPrintsOneJsonLineWithTheAcceptanceFields) {
  const AppRun r = run("--eval " + shipped_weights() + " --episodes 4 --dynamic-obstacles 0 --seed 3");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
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
  const AppRun bare = run("--eval " + shipped_weights() + " --episodes 4 --dynamic-obstacles 0 --seed 3 --no-shield");
  ASSERT_EQ(bare.rc, 0) << bare.out;
  const auto b = nlohmann::json::parse(bare.out);
  EXPECT_FALSE(b.at("shield").get<bool>());
  EXPECT_FALSE(b.contains("actor_only"));
  EXPECT_EQ(b.at("goals"), j.at("actor_only").at("goals"));
}

TEST(TrainApp, StandStillBaselineTimesOutWithoutObstaclesAndIsHitAmongThem) {
  AppRun r = run("--eval-baseline stop --episodes 6 --dynamic-obstacles 0");
  ASSERT_EQ(r.rc, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("timeouts"), 6) << "a robot that never moves in a static arena neither arrives nor hits";
  EXPECT_EQ(j.at("collisions"), 0);
  r = run("--eval-baseline stop --episodes 40 --dynamic-obstacles 6");
  ASSERT_EQ(r.rc, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("goals"), 0);
  EXPECT_GT(j.at("collisions").get<int>(), 0) << "six bouncing obstacles find a still robot within 60 s";
}

TEST(TrainApp, CorruptWeightsAndBadOptionsFailNamingTheProblem) {
  const std::string bad = (fs::path(::testing::TempDir()) / "corrupt.safetensors").string();
  std::ofstream(bad) << "this is not a safetensors file";
  AppRun r = run("--eval " + bad);
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("corrupt.safetensors"), std::string::npos) << r.out;
  r = run("--eval-baseline sideways");
  EXPECT_NE(r.rc, 0);
  r = run("--eval " + shipped_weights() + " --lidar-noise 2");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("--lidar-noise"), std::string::npos) << r.out;
  r = run("--steps 10");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("--out"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace fhdrl
