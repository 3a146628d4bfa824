// Every app's --seed takes 0 .. 2^64 − 1 exactly: no wrap of -1, no clamp of 2^64, no "" as 0.
#include "apps/app_runner.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>

namespace fhdrl {
namespace {

std::string scenario1() { return test::data_dir() + "/maps/scenario1.yaml"; }

TEST(SeedOption, RefusedUnlessAWholeNumberInRange) {
  const std::string map_args = " --map " + scenario1() + " --out /tmp/fhdrl_seed_test";
  const std::pair<std::string, std::string> apps[] = {
      {"fhdrl_explore", map_args}, {"fhdrl_reference", map_args}, {"fhdrl_train", " --eval --episodes 1"}};
  for (const auto& [app, rest] : apps) {
    for (const std::string bad : {"-1", "18446744073709551616", "''", "1.5", "1e3", "+2", "0x10"}) {
      const test::AppRun r = test::run_app(app, "--seed " + bad + rest);
      EXPECT_EQ(r.status, 1) << app << " --seed " << bad << ": " << r.output;
      EXPECT_NE(r.output.find("--seed"), std::string::npos) << app << " --seed " << bad << ": " << r.output;
    }
  }
  // The largest seed is a seed like any other (the reference only draws the start pose from it).
  const test::AppRun max = test::run_app("fhdrl_reference", "--seed 18446744073709551615 --map " + scenario1() +
                                                                " --out /tmp/fhdrl_seed_test_max");
  EXPECT_EQ(max.status, 0) << max.output;
}

}  // namespace
}  // namespace fhdrl
