// Runs the built fhdrl_reference on scenario I and on bad input.
#include "apps/app_runner.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

std::string scenario1() { return test::data_dir() + "/maps/scenario1.yaml"; }

TEST(ReferenceApp, WritesTheTourAsJsonAndAPicture) {
  const fs::path out = fs::temp_directory_path() / ("fhdrl_reference_app_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const test::AppRun r = test::run_app("fhdrl_reference", "--map " + scenario1() + " --seed 1 --out " + out.string(), false);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  // Scenario I needs more than the start's own view, and its tour is shorter than a lap of the map.
  EXPECT_GT(j["distance_m"].get<double>(), 1.0);
  EXPECT_LT(j["distance_m"].get<double>(), 100.0);
  EXPECT_NEAR(j["time_s"].get<double>(), j["distance_m"].get<double>() / 0.26, 1e-6);
  EXPECT_GE(j["viewpoints"].size(), 2u);
  EXPECT_NE(j["what"].get<std::string>().find("UPPER bound"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "reference.json"));
  EXPECT_GT(fs::file_size(out / "reference.png"), 100u);
  fs::remove_all(out);
}

TEST(ReferenceApp, BadInputExitsOneNamingIt) {
  const test::AppRun spacing = test::run_app("fhdrl_reference", "--map " + scenario1() + " --spacing -1 --out /tmp/x");
  EXPECT_EQ(spacing.status, 1) << spacing.output;
  EXPECT_NE(spacing.output.find("--spacing"), std::string::npos) << spacing.output;
  const test::AppRun missing = test::run_app("fhdrl_reference", "--map /nonexistent.yaml --out /tmp/x");
  EXPECT_EQ(missing.status, 1) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent.yaml"), std::string::npos) << missing.output;
  const test::AppRun help = test::run_app("fhdrl_reference", "--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("Exit status"), std::string::npos);
}

}  // namespace
}  // namespace fhdrl
