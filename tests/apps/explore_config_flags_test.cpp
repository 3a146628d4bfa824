// fhdrl_explore: a value set in --config holds unless its flag is given (the --selector default used
// to override the config's heuristic.selector).
#include <fhdrl/io/atomic_file.hpp>

#include "apps/app_runner.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <string>

namespace fhdrl {
namespace {

std::string scenario1() {
  return test::data_dir() + "/maps/scenario1.yaml";
}

TEST(ExploreConfigFlags, TheConfigsSelectorHoldsUnlessTheFlagIsGiven) {
  const std::string config =
      (std::filesystem::temp_directory_path() / ("fhdrl_explore_flags_" + std::to_string(::getpid()) + ".yaml")).string();
  write_file_atomically(config, "heuristic:\n  selector: nf\nloop:\n  time_limit_s: 5\n");
  const auto selector_of = [&](const std::string& flags) {
    const test::AppRun r = test::run_app("fhdrl_explore", "--map " + scenario1() + " --config " + config + flags, false);
    EXPECT_TRUE(r.status == 0 || r.status == 2) << r.output;  // 5 simulated seconds: not completed
    return nlohmann::json::parse(r.output).at("selector").get<std::string>();
  };
  EXPECT_EQ(selector_of(""), "nf");
  EXPECT_EQ(selector_of(" --selector cfe"), "cfe");
  std::filesystem::remove(config);
}

}  // namespace
}  // namespace fhdrl
