// Heuristic sweeps: axes, combinations, names and the ranking.
#include <fhdrl/benchmark/sweeps.hpp>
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

TEST(Sweep, ParsesAxesExpandsCombinationsAndRanks) {
  const auto axes = parse_sweep("alpha=1:1.6,gamma=0.2:0.3:0.5");
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_EQ(axes[1].values, (std::vector<double>{0.2, 0.3, 0.5}));
  HeuristicConfig base;
  base.beta = 4.9;
  const auto methods = sweep_methods(axes, base);
  ASSERT_EQ(methods.size(), 6u);
  std::set<std::string> names;
  for (const auto& m : methods) {
    names.insert(m.name);
    ASSERT_TRUE(m.heuristic);
    EXPECT_DOUBLE_EQ(m.heuristic->beta, 4.9);
    const auto back = parse_sweep_method_name(m.name);
    ASSERT_TRUE(back);
    EXPECT_DOUBLE_EQ(back->alpha, m.heuristic->alpha);
    EXPECT_DOUBLE_EQ(back->gamma, m.heuristic->gamma);
    EXPECT_EQ(benchmark_method(m.name).heuristic->gamma, m.heuristic->gamma);
  }
  EXPECT_EQ(names.size(), 6u);
  EXPECT_EQ(sweep_method_name(*methods[0].heuristic), "fh_a1_b4.9_g0.2");
  EXPECT_THROW(parse_sweep("alpha"), ParameterError);
  EXPECT_THROW(parse_sweep("delta=1:2"), ParameterError);
  EXPECT_THROW(parse_sweep("alpha=1:x"), ParameterError);
  EXPECT_THROW(sweep_methods(parse_sweep("alpha=1,alpha=2"), base), ParameterError);
  EXPECT_THROW(sweep_methods(parse_sweep("gamma=1.5"), base), ParameterError);
  EXPECT_FALSE(parse_sweep_method_name("fh").has_value());

  // Mean times: A = (100 + 300) / 2 = 200, B = (120 + 200) / 2 = 160, C = 50 but uncompleted.
  // Mean distances: A = (30 + 10) / 2 = 20, B = (25 + 30) / 2 = 27.5, C = 1, D = 2.
  std::vector<TrialRow> rows{row("m1", "fh_a1_b3_g0.2", 1, 30, 100), row("m2", "fh_a1_b3_g0.2", 1, 10, 300),
                             row("m1", "fh_a2_b3_g0.2", 1, 25, 120), row("m2", "fh_a2_b3_g0.2", 1, 30, 200),
                             row("m1", "fh_a3_b3_g0.2", 1, 1, 50)};
  rows.back().completed = false;
  rows.push_back(row("m1", "fh_a4_b3_g0.2", 1, 2, 40, 80.0));  // ended early: only 80 % explored
  const std::string csv = sweep_csv(rows);
  EXPECT_NE(csv.find("1,2,fh_a2_b3_g0.2,2,3,0.2,2,0,160,27.5,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("2,1,fh_a1_b3_g0.2,1,3,0.2,2,0,200,20,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("4,3,fh_a3_b3_g0.2,3,3,0.2,1,1,50,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("3,4,fh_a4_b3_g0.2,4,3,0.2,1,1,40,2,80,"), std::string::npos) << csv;  // 40 < 50: ranks above
  EXPECT_NE(sweep_csv(rows, 75.0).find("1,1,fh_a4_b3_g0.2"), std::string::npos);  // full at 75 %
  const std::string md = sweep_markdown(rows);
  EXPECT_NE(md.find("Best by time: α = 2, β = 3, γ = 0.2"), std::string::npos) << md;
}

}  // namespace
}  // namespace fhdrl
