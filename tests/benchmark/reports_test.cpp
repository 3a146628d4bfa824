// The outputs of a finished run: tables always, the sweep ranking only for sweep rows.
#include <fhdrl/benchmark/reports.hpp>
#include <fhdrl/io/atomic_file.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "benchmark/trial_rows.hpp"

namespace fhdrl {
namespace {

namespace fs = std::filesystem;
using test::row;
using test::TempDir;

TEST(Reports, TablesAlwaysSweepFilesForSweepRows) {
  TempDir dir;
  write_benchmark_reports({row("m", "nf", 1, 5, 50), row("m", "fh", 1, 4, 40)}, dir.str(), false);
  EXPECT_NE(read_file(dir.str() + "/table.md").find("| fh (FH w/o DRL) |"), std::string::npos);
  EXPECT_EQ(read_file(dir.str() + "/table.csv").rfind("method,map,", 0), 0u);
  EXPECT_FALSE(fs::exists(dir.str() + "/sweep.md"));
  EXPECT_FALSE(fs::exists(dir.str() + "/figures"));
  write_benchmark_reports({row("m", "fh_a1_b3_g0.2", 1, 5, 50)}, dir.str(), false);
  EXPECT_NE(read_file(dir.str() + "/sweep.md").find("Best by time"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir.str() + "/sweep.csv"));
}

}  // namespace
}  // namespace fhdrl
