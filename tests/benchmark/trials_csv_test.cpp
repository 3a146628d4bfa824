// The trials CSV store: round trips, torn last lines, other column orders, malformed rows.
#include <fhdrl/benchmark/trials_csv.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "benchmark/trial_rows.hpp"

namespace fhdrl {
namespace {

using test::failed_row;
using test::row;
using test::TempDir;

TEST(TrialsCsv, RoundTripsRowsWithAwkwardFields) {
  const std::vector<TrialRow> rows{row("a", "nf", 1, 1.25, 10.5), failed_row("a", "fh-td3", 2)};
  std::string text = trial_csv_header();
  for (const auto& r : rows) text += trial_csv_line(r);
  int torn = -1;
  const auto back = parse_trials_csv(text, "t.csv", &torn);
  EXPECT_EQ(torn, 0);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(same_outcome(back[0], rows[0]));
  EXPECT_TRUE(same_outcome(back[1], rows[1]));
  EXPECT_EQ(back[1].error, rows[1].error);
  EXPECT_TRUE(back[1].failed);
  TrialRow other = rows[0];
  other.wall_s = 99.0;  // wall time is not part of the outcome
  EXPECT_TRUE(same_outcome(other, rows[0]));
  other.distance_m += 0.001;
  EXPECT_FALSE(same_outcome(other, rows[0]));
}

TEST(TrialsCsv, TornLastLineIsDroppedAndRepaired) {
  TempDir dir;
  const std::string path = dir.str() + "/trials.csv";
  const std::string whole = trial_csv_line(row("a", "nf", 2, 2, 20));
  write_file_atomically(path, trial_csv_header() + trial_csv_line(row("a", "nf", 1, 1, 10)) + whole.substr(0, whole.size() / 2));
  int torn = 0;
  EXPECT_EQ(read_trials_csv(path, &torn).size(), 1u);
  EXPECT_EQ(torn, 1);
  {
    TrialsCsvWriter writer(path);
    writer.append(row("a", "nf", 2, 2, 20));
  }
  const auto rows = read_trials_csv(path, &torn);
  EXPECT_EQ(torn, 0);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].seed, 2u);
  EXPECT_DOUBLE_EQ(rows[1].time_s, 20.0);
  // A file in another column order is rewritten in this one before rows are appended.
  write_file_atomically(path, "seed,method,map,status,completed,time_s,distance_m,exploration_rate,collisions,goals,"
                              "blacklisted,wall_s\n7,nf,b,ok,1,70,7,99,0,1,0,0.5\n");
  {
    TrialsCsvWriter writer(path);
    writer.append(row("b", "nf", 8, 8, 80));
  }
  const auto mixed = read_trials_csv(path);
  ASSERT_EQ(mixed.size(), 2u);
  EXPECT_EQ(mixed[0].seed, 7u);
  EXPECT_EQ(mixed[0].map, "b");
  EXPECT_DOUBLE_EQ(mixed[0].time_s, 70.0);
  EXPECT_EQ(mixed[1].seed, 8u);
  EXPECT_EQ(read_file(path).rfind(trial_csv_header(), 0), 0u);
  // A header-only tear (nothing but half a header) becomes an empty file with a fresh header.
  write_file_atomically(path, trial_csv_header().substr(0, 7));
  { TrialsCsvWriter writer(path); }
  EXPECT_EQ(read_file(path), trial_csv_header());
}

TEST(TrialsCsv, MalformedRowNamesFileAndLine) {
  const std::string text = trial_csv_header() + "a,nf,x,ok,1,1,1,1,0,0,0,0,0,nf,classical,,,\n";
  try {
    parse_trials_csv(text, "bad.csv");
    FAIL() << "expected a FormatError";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos);
  }
}

}  // namespace
}  // namespace fhdrl
