// Whole runs on a tiny map: resume without duplicates, failed rows, settings, shards merged, figures.
#include <fhdrl/benchmark/figures.hpp>
#include <fhdrl/benchmark/runner.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/map_io.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "exploration/world_builder.hpp"
#include "benchmark/trial_rows.hpp"

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

using test::failed_row;
using test::row;
using test::TempDir;

// A small two-room world on disk and a short trial budget, so whole runs take a second or two.
std::string tiny_map(const std::string& dir) {
  const OccupancyGrid world = test::make_world(4.0, 3.0, {{1.9, 0.0, 2.1, 1.0}, {1.9, 2.0, 2.1, 3.0}});
  const std::string path = dir + "/tiny.yaml";
  save_map(world, path);
  return path;
}

ExplorationConfig short_config() {
  ExplorationConfig c;
  c.loop.time_limit_s = 60.0;
  return c;
}

std::set<std::tuple<std::string, std::string, std::uint64_t>> keys(const std::vector<TrialRow>& rows) {
  std::set<std::tuple<std::string, std::string, std::uint64_t>> k;
  for (const auto& r : rows) k.emplace(r.map, r.method, r.seed);
  return k;
}

TEST(RunBenchmark, ResumesWithoutDuplicatesRecordsFailuresAndMerges) {
  TempDir dir;
  const std::string map = tiny_map(dir.str());
  const std::vector<BenchmarkMethod> methods{benchmark_method("nf"), benchmark_method("fh")};
  const auto jobs = plan_trials({map}, methods, 2);
  BenchmarkOptions opt;
  opt.out_dir = dir.str() + "/full";
  opt.jobs = 2;
  int progress_calls = 0;
  opt.on_progress = [&](const BenchmarkProgress&) { ++progress_calls; };

  // Pretend an earlier run finished nf/seed 1 and was killed while writing the next row.
  fs::create_directories(opt.out_dir);
  const TrialRow first = run_trial_job(jobs[2], short_config(), opt.out_dir);  // sorted: fh 1, fh 2, nf 1, nf 2
  ASSERT_EQ(first.method, "nf");
  ASSERT_FALSE(first.failed) << first.error;
  const std::string torn = trial_csv_line(row("tiny", "nf", 2, 1, 1));
  write_file_atomically(opt.out_dir + "/trials.csv", trial_csv_header() + trial_csv_line(first) + torn.substr(0, 10));

  const auto rows = run_benchmark(jobs, short_config(), opt);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(keys(rows).size(), 4u);
  EXPECT_GE(progress_calls, 1 + 2 * 3);  // start, then a start and a finish per trial run
  for (const auto& r : rows) {
    EXPECT_FALSE(r.failed) << r.error;
    EXPECT_GT(r.distance_m, 0.0);
    EXPECT_TRUE(fs::exists(trial_dir(opt.out_dir, r.map, r.method, r.seed) + "/timeline.csv"));
    EXPECT_TRUE(fs::exists(trial_dir(opt.out_dir, r.map, r.method, r.seed) + "/trajectory.csv"));
  }

  // A rerun skips everything.
  BenchmarkProgress last;
  opt.on_progress = [&](const BenchmarkProgress& p) { last = p; };
  EXPECT_EQ(run_benchmark(jobs, short_config(), opt).size(), 4u);
  EXPECT_EQ(last.skipped, 4);
  EXPECT_EQ(last.done, 4);

  // Settings are recorded by the first run that gives them; a resume with others is refused.
  opt.settings = "{\"time_limit_s\": 60}\n";
  EXPECT_EQ(run_benchmark(jobs, short_config(), opt).size(), 4u);
  EXPECT_EQ(read_file(opt.out_dir + "/settings.txt"), opt.settings);
  EXPECT_EQ(run_benchmark(jobs, short_config(), opt).size(), 4u) << "the same settings resume";
  BenchmarkOptions other = opt;
  other.settings = "{\"time_limit_s\": 90}\n";
  try {
    run_benchmark(jobs, short_config(), other);
    FAIL() << "a resume with other settings must be refused";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("settings.txt"), std::string::npos) << e.what();
  }
  opt.settings.clear();

  // A trial that throws is a failed row, not a crash; --retry-failed reruns it.
  std::vector<TrialJob> bad = plan_trials({map}, {benchmark_method("fh-td3")}, 1);
  opt.td3_weights = dir.str() + "/missing.safetensors";
  auto with_bad = run_benchmark(bad, short_config(), opt);
  ASSERT_EQ(with_bad.size(), 5u);
  EXPECT_TRUE(with_bad.back().failed);
  EXPECT_NE(with_bad.back().error.find("missing.safetensors"), std::string::npos) << with_bad.back().error;
  opt.retry_failed = true;
  with_bad = run_benchmark(bad, short_config(), opt);
  EXPECT_EQ(with_bad.size(), 5u);  // the old failed row was replaced, not duplicated
  EXPECT_EQ(last.skipped, 0);

  // Two shards merged equal the single run, order aside.
  BenchmarkOptions a = opt, b = opt;
  a.out_dir = dir.str() + "/shard1";
  b.out_dir = dir.str() + "/shard2";
  a.jobs = b.jobs = 1;
  EXPECT_EQ(run_benchmark(shard_trials(jobs, 1, 2), short_config(), a).size(), 2u);
  EXPECT_EQ(run_benchmark(shard_trials(jobs, 2, 2), short_config(), b).size(), 2u);
  const auto merged = merge_benchmark_dirs({a.out_dir, b.out_dir}, dir.str() + "/merged");
  ASSERT_EQ(merged.size(), 4u);
  for (const auto& m : merged) {
    const auto same = std::find_if(rows.begin(), rows.end(), [&](const TrialRow& r) {
      return r.map == m.map && r.method == m.method && r.seed == m.seed;
    });
    ASSERT_NE(same, rows.end());
    EXPECT_TRUE(same_outcome(*same, m)) << trial_csv_line(*same) << trial_csv_line(m);
    EXPECT_TRUE(fs::exists(trial_dir(dir.str() + "/merged", m.map, m.method, m.seed) + "/summary.json"));
  }
  EXPECT_EQ(read_trials_csv(dir.str() + "/merged/trials.csv").size(), 4u);
  // Overlapping inputs that agree merge; a disagreement is an error naming the trial.
  EXPECT_EQ(merge_benchmark_dirs({a.out_dir, opt.out_dir}, dir.str() + "/merged2").size(), 5u);
  auto changed = read_trials_csv(b.out_dir + "/trials.csv");
  changed[0].distance_m += 1.0;
  std::string text = trial_csv_header();
  for (const auto& r : changed) text += trial_csv_line(r);
  write_file_atomically(b.out_dir + "/trials.csv", text);
  EXPECT_THROW(merge_benchmark_dirs({opt.out_dir, b.out_dir}, dir.str() + "/merged3"), ParameterError);

  // Figures from the per-trial files.
  const auto figures = write_benchmark_figures(rows, opt.out_dir);
  EXPECT_EQ(figures.size(), 4u);
  for (const auto& f : figures) EXPECT_GT(fs::file_size(f), 1000u) << f;
}

}  // namespace
}  // namespace fhdrl
