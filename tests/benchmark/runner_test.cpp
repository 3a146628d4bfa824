// Benchmark runner: table statistics, trials.csv atomicity and resume, shards, merge, sweep, plots.
#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/benchmark.hpp>
#include <fhdrl/exploration/benchmark_figures.hpp>
#include <fhdrl/exploration/benchmark_table.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/viz/plots.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include "exploration/world_builder.hpp"

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

TrialRow row(const std::string& map, const std::string& method, std::uint64_t seed, double dist, double time,
             double rate = 99.0, int collisions = 0) {
  TrialRow r;
  r.map = map;
  r.method = method;
  r.seed = seed;
  r.selector = method;
  r.controller = "classical";
  r.completed = true;
  r.end_reason = "no_frontiers";
  r.distance_m = dist;
  r.time_s = time;
  r.exploration_rate = rate;
  r.collisions = collisions;
  r.goals = 3;
  r.wall_s = 0.25;
  return r;
}

TrialRow failed_row(const std::string& map, const std::string& method, std::uint64_t seed) {
  TrialRow r = row(map, method, seed, 0.0, 0.0, 0.0);
  r.failed = true;
  r.completed = false;
  r.end_reason.clear();
  r.error = "boom, \"quoted\"\nsecond line";
  return r;
}

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() / ("fhdrl_bench_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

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
  EXPECT_THROW(benchmark_method("fastest"), ParameterError);
  EXPECT_EQ(benchmark_method("fh-td3").controller, "td3");
  EXPECT_EQ(benchmark_method("fh-td3").selector, "fh");
}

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

TEST(Plots, ResampleTicksAndRender) {
  const std::vector<double> x{0, 2, 4}, y{0, 10, 30};
  const auto r = resample_series(x, y, {-1, 0, 1, 3, 4, 10});
  EXPECT_EQ(r, (std::vector<double>{0, 0, 5, 20, 30, 30}));
  EXPECT_EQ(nice_ticks(0, 100, 5), (std::vector<double>{0, 20, 40, 60, 80, 100}));
  EXPECT_EQ(nice_ticks(0, 7, 6), (std::vector<double>{0, 2, 4, 6}));
  LinePlot plot;
  plot.title = "t";
  plot.series.push_back({"a", x, y, {0, 5, 20}, {0, 15, 40}});
  const cv::Mat img = render_line_plot(plot);
  EXPECT_EQ(img.cols, plot.width_px);
  EXPECT_EQ(img.rows, plot.height_px);
  plot.series.push_back({"bad", x, {1, 2}, {}, {}});
  EXPECT_THROW(render_line_plot(plot), ParameterError);
  EXPECT_NE(series_color(0), series_color(1));
}

}  // namespace
}  // namespace fhdrl
