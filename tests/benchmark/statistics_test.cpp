// Statistics per (method, map) and the comparison table built from them.
#include <fhdrl/benchmark/statistics.hpp>
#include <fhdrl/benchmark/tables.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "benchmark/trial_rows.hpp"

namespace fhdrl {
namespace {

using test::failed_row;
using test::row;
using test::TempDir;

TEST(SampleStats, MatchesHandComputedValues) {
  // mean 5; squared deviations 9+1+1+1+0+0+4+16 = 32; sample variance 32/7.
  const SampleStats s = sample_stats({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.min, 2.0);
  EXPECT_DOUBLE_EQ(s.max, 9.0);
  EXPECT_NEAR(s.stddev, std::sqrt(32.0 / 7.0), 1e-12);
  EXPECT_DOUBLE_EQ(sample_stats({3.5}).stddev, 0.0);
  EXPECT_EQ(sample_stats({}).n, 0);
}

TEST(SummarizeTrials, StatisticsAndRatiosToNf) {
  const std::vector<TrialRow> rows{row("scenario1", "nf", 1, 10, 100, 98, 1), row("scenario1", "nf", 2, 14, 140, 100, 0),
                                   row("scenario1", "fh", 1, 6, 50), row("scenario1", "fh", 2, 8, 60),
                                   row("scenario1", "fh", 3, 10, 70, 99, 2), failed_row("scenario1", "fh", 4)};
  const auto stats = summarize_trials(rows, {"nf", "fh"}, {"scenario1"});
  ASSERT_EQ(stats.size(), 2u);
  const MethodMapStats& nf = stats[0];
  const MethodMapStats& fh = stats[1];
  EXPECT_EQ(nf.method, "nf");
  EXPECT_DOUBLE_EQ(nf.distance_m.mean, 12.0);
  EXPECT_NEAR(nf.distance_m.stddev, std::sqrt(8.0), 1e-12);  // (4 + 4) / 1
  EXPECT_DOUBLE_EQ(nf.exploration_rate.mean, 99.0);
  EXPECT_DOUBLE_EQ(nf.collisions.mean, 0.5);
  EXPECT_EQ(fh.trials, 4);
  EXPECT_EQ(fh.failed, 1);
  EXPECT_EQ(fh.completed, 3);
  EXPECT_EQ(fh.time_s.n, 3);  // the failed trial is not a zero in the statistics
  EXPECT_DOUBLE_EQ(fh.time_s.mean, 60.0);
  EXPECT_DOUBLE_EQ(fh.time_s.min, 50.0);
  EXPECT_DOUBLE_EQ(fh.time_s.max, 70.0);
  EXPECT_NEAR(fh.time_s.stddev, 10.0, 1e-12);
  ASSERT_TRUE(fh.distance_ratio_nf && fh.time_ratio_nf);
  EXPECT_NEAR(*fh.distance_ratio_nf, 8.0 / 12.0, 1e-12);
  EXPECT_NEAR(*fh.time_ratio_nf, 60.0 / 120.0, 1e-12);
  EXPECT_NEAR(*nf.time_ratio_nf, 1.0, 1e-12);

  const std::string md = table_markdown(stats, {"nf", "fh"}, {"scenario1"});
  EXPECT_NE(md.find("| 60.0 | 50.0 | 70.0 | 10.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.67 | 0.50 |"), std::string::npos) << md;
  EXPECT_NE(md.find("3/4 (1 failed)"), std::string::npos);
  EXPECT_NE(md.find("THE PAPER'S NUMBERS"), std::string::npos);
  EXPECT_NE(md.find("13.15"), std::string::npos);  // FH w/o DRL, scenario I distance, from the paper
  const std::string csv = table_csv(stats);
  EXPECT_NE(csv.find("fh,scenario1,4,1,3,8,6,10,2,60,50,70,10,"), std::string::npos) << csv;
}

TEST(SummarizeTrials, NoRatioWithoutNf) {
  const auto stats = summarize_trials({row("m", "fh", 1, 5, 50)}, {"fh"}, {"m"});
  ASSERT_EQ(stats.size(), 1u);
  EXPECT_FALSE(stats[0].distance_ratio_nf.has_value());
  EXPECT_EQ(table_markdown(stats, {"fh"}, {"m"}).find("THE PAPER"), std::string::npos);  // no scenario map
}

}  // namespace
}  // namespace fhdrl
