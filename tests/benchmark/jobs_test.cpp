// Methods by name, trial planning and shards.
#include <fhdrl/benchmark/jobs.hpp>
#include <fhdrl/core/error.hpp>

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "benchmark/trial_rows.hpp"

namespace fhdrl {
namespace {

using test::failed_row;
using test::row;
using test::TempDir;

TEST(Shards, AreDisjointAndCoverEveryTrial) {
  std::vector<BenchmarkMethod> methods{benchmark_method("nf"), benchmark_method("fh")};
  const auto jobs = plan_trials({"x/b.yaml", "y/a.yaml"}, methods, 5);
  ASSERT_EQ(jobs.size(), 20u);
  EXPECT_EQ(jobs.front().map, "a");  // sorted by (map, method, seed)
  EXPECT_EQ(jobs.front().method.name, "fh");
  std::multiset<std::string> seen;
  std::vector<std::size_t> sizes;
  for (int i = 1; i <= 3; ++i) {
    const auto part = shard_trials(jobs, i, 3);
    sizes.push_back(part.size());
    for (const auto& j : part) seen.insert(j.map + "/" + j.method.name + "/" + std::to_string(j.seed));
  }
  EXPECT_EQ(sizes, (std::vector<std::size_t>{7, 7, 6}));
  EXPECT_EQ(seen.size(), 20u);
  EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()).size(), 20u);  // no trial twice
  EXPECT_EQ(shard_trials(jobs, 2, 3).front().seed, 2u);
  EXPECT_EQ(parse_shard("2/4"), std::make_pair(2, 4));
  EXPECT_THROW(parse_shard("0/4"), ParameterError);
  EXPECT_THROW(parse_shard("5/4"), ParameterError);
  EXPECT_THROW(parse_shard("2-4"), ParameterError);
  EXPECT_THROW(plan_trials({"x/a.yaml", "y/a.yaml"}, methods, 1), ParameterError);
  // The same map twice is a mistake in the command line, not a request to run it once.
  try {
    plan_trials({"x/a.yaml", "x/a.yaml"}, methods, 1);
    FAIL() << "a map listed twice must be refused";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("twice"), std::string::npos) << e.what();
  }
  EXPECT_THROW(benchmark_method("fastest"), ParameterError);
  EXPECT_EQ(benchmark_method("fh-td3").controller, ControllerKind::Td3);
  EXPECT_EQ(benchmark_method("fh-td3").selector, "fh");
  EXPECT_EQ(benchmark_method("nf").controller, ControllerKind::Classical);
}

}  // namespace
}  // namespace fhdrl
