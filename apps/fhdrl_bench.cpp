// fhdrl_bench: maps x methods x seeds of exploration trials on worker threads, resumable and
// shardable, with the paper-style table and figures; also merges shard directories and sweeps
// the FH heuristic's alpha, beta, gamma.
#include <fhdrl/benchmark/jobs.hpp>
#include <fhdrl/benchmark/progress.hpp>
#include <fhdrl/benchmark/reference_tour.hpp>
#include <fhdrl/benchmark/reports.hpp>
#include <fhdrl/benchmark/run_settings.hpp>
#include <fhdrl/benchmark/runner.hpp>
#include <fhdrl/benchmark/sweeps.hpp>
#include <fhdrl/benchmark/trials_csv.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/exploration/exploration_config.hpp>

#include "app_common.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

namespace {

const char* const kDescription =
    "Runs exploration trials for every map x method x seed on worker threads and writes the paper-style\n"
    "comparison table (table.md, table.csv) and figures (figures/*.png).\n\n"
    "Methods: SELECTOR runs that selector with the classical controller, SELECTOR-td3 with the TD3\n"
    "controller, for every selector: fh (FH w/o DRL) and fh-td3 (FH w/ DRL), fh-as-coded, nf, cfe, gdae,\n"
    "explore-lite, fh-path, gain, tour and tour-td3, ... --seeds N runs seeds 1..N; the start pose of a\n"
    "seed comes from default_start_pose, so every method starts from the same pose on a map.\n\n"
    "Output DIR/: trials.csv (one row per finished trial, appended at once, so an interrupted run loses\n"
    "nothing and a rerun skips what is done), trials/<map>/<method>/seed_<n>/{summary.json,timeline.csv,\n"
    "trajectory.csv}, table.md, table.csv, figures/. A trial that throws is a row with status failed.\n\n"
    "Shards: --shard I/N (1-based) runs jobs I-1, I-1+N, ... of the list sorted by (map, method, seed);\n"
    "combine shard directories with --merge DIR1,DIR2 --out D (duplicates must agree).\n\n"
    "Sweep: --sweep alpha=1.0:1.6:2.5,beta=3:4.9:8,gamma=0.2:0.4:0.5 (or one --sweep per parameter) runs\n"
    "selector fh with every combination and writes DIR/sweep.md and sweep.csv ranked by mean time.\n\n"
    "Reference: --reference also computes, for every map and seed, the full-knowledge reference tour from\n"
    "the trials' start (see fhdrl_reference; an UPPER bound on the optimal watchman route, not a lower\n"
    "bound), writes DIR/reference.csv and adds the column \"dist ÷ reference\" (mean over seeds of trial\n"
    "distance / reference distance) to table.md.\n\n"
    "Example:\n  fhdrl_bench --maps data/maps/scenario1.yaml,data/maps/scenario2.yaml --methods fh,nf --seeds 3 --out out/b";

struct BenchArgs {
  std::string maps, methods = "nf,cfe,gdae,fh,fh-td3,fh-as-coded", shard, config_path, out_dir, merge, weights;
  std::vector<std::string> sweeps;
  int seeds = 10;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::optional<double> time_limit;
  bool retry_failed = false, no_figures = false, reference = false;
};

void add_options(CLI::App& app, BenchArgs& a) {
  app.add_option("--maps", a.maps, "comma-separated map_server YAML files");
  app.add_option("--methods", a.methods, "comma-separated methods")->capture_default_str();
  app.add_option("--seeds", a.seeds, "run seeds 1..N")->capture_default_str();
  app.add_option("--jobs", a.jobs, "worker threads [default: hardware concurrency]");
  app.add_option("--shard", a.shard, "run only slice I of N (1-based, I/N) of the sorted trial list");
  app.add_option("--config", a.config_path, "YAML overriding the exploration defaults");
  app.add_option("--time-limit", a.time_limit, "simulated seconds per trial before giving up, [default: max(10800, loop.time_limit_per_m2_s (20) x the explorable m²)]");
  app.add_option("--weights", a.weights, "TD3 actor (safetensors) for fh-td3 [default: the shipped one]");
  app.add_option("--sweep", a.sweeps, "NAME=V1:V2:...[,NAME=...] over alpha, beta, gamma (replaces --methods)");
  app.add_option("--merge", a.merge, "comma-separated run directories to merge into --out");
  app.add_flag("--retry-failed", a.retry_failed, "rerun trials recorded as failed");
  app.add_flag("--no-figures", a.no_figures, "skip the PNG figures");
  app.add_flag("--reference", a.reference,
               "also compute the full-knowledge reference tour per map and seed (an upper bound on the optimal "
               "watchman route): DIR/reference.csv and a dist ÷ reference column in table.md");
  app.add_option("--out", a.out_dir, "output directory")->required();
}

// The reports, with the reference tours of every (map, seed) in the rows when --reference asks.
void write_reports(const BenchArgs& a, const std::vector<fhdrl::TrialRow>& rows, const fhdrl::ExplorationConfig& config,
                   bool figures) {
  if (!a.reference) return fhdrl::write_benchmark_reports(rows, a.out_dir, figures);
  const auto references = fhdrl::benchmark_references(rows, config, a.jobs);
  fhdrl::write_benchmark_reports(rows, a.out_dir, figures, &references);
}

int merge_runs(const BenchArgs& a) {
  const auto rows = fhdrl::merge_benchmark_dirs(fhdrl::split_nonempty(a.merge, ','), a.out_dir);
  fhdrl::ExplorationConfig config;
  if (a.reference && !a.config_path.empty()) config = fhdrl::load_exploration_config(a.config_path);
  write_reports(a, rows, config, !a.no_figures);
  std::cerr << "merged " << rows.size() << " trials into " << a.out_dir << "/ (trials.csv, table.md, figures/)\n";
  return fhdrl::app::kExitOk;
}

std::vector<fhdrl::BenchmarkMethod> chosen_methods(const BenchArgs& a, const fhdrl::HeuristicConfig& base) {
  if (!a.sweeps.empty()) {
    std::vector<fhdrl::SweepAxis> axes;
    for (const auto& t : a.sweeps)
      for (auto& axis : fhdrl::parse_sweep(t)) axes.push_back(axis);
    return fhdrl::sweep_methods(axes, base);
  }
  std::vector<fhdrl::BenchmarkMethod> methods;
  for (const auto& name : fhdrl::split_nonempty(a.methods, ',')) methods.push_back(fhdrl::benchmark_method(name));
  if (methods.empty()) throw fhdrl::ParameterError("--methods", "needs at least one method");
  return methods;
}

std::vector<fhdrl::TrialJob> chosen_trials(const BenchArgs& a, const std::vector<fhdrl::BenchmarkMethod>& methods) {
  const auto map_paths = fhdrl::split_nonempty(a.maps, ',');
  if (map_paths.empty()) throw fhdrl::ParameterError("--maps", "needs at least one map YAML");
  for (const auto& p : map_paths)
    if (!std::filesystem::exists(p)) throw fhdrl::FileError(p, "no such map file (--maps)");
  auto trials = fhdrl::plan_trials(map_paths, methods, a.seeds);
  if (a.shard.empty()) return trials;
  const auto [index, count] = fhdrl::parse_shard(a.shard);
  return fhdrl::shard_trials(trials, index, count);
}

int run_trials(BenchArgs a) {
  fhdrl::ExplorationConfig config;
  if (!a.config_path.empty()) config = fhdrl::load_exploration_config(a.config_path);
  if (a.time_limit) {
    config.loop.time_limit_s = *a.time_limit;
  }
  config.validate();
  const auto methods = chosen_methods(a, config.heuristic);
  const auto trials = chosen_trials(a, methods);
  const bool uses_td3 = std::any_of(methods.begin(), methods.end(), [](const fhdrl::BenchmarkMethod& m) {
    return m.controller == fhdrl::ControllerKind::Td3;
  });
  // The shipped actor, resolved here so that settings.txt can hash it.
  if (uses_td3 && a.weights.empty()) a.weights = fhdrl::app::shipped_weights();

  fhdrl::ProgressBar bar(stderr, isatty(fileno(stderr)) != 0);
  fhdrl::BenchmarkOptions options;
  options.out_dir = a.out_dir;
  options.jobs = a.jobs;
  options.retry_failed = a.retry_failed;
  options.td3_weights = a.weights;
  options.settings = fhdrl::run_settings_text(a.config_path, config.loop.time_limit_s, uses_td3 ? a.weights : "");
  fhdrl::BenchmarkProgress last;
  options.on_progress = [&](const fhdrl::BenchmarkProgress& p) {
    last = p;
    bar.update(p);
  };
  const auto start = std::chrono::steady_clock::now();
  const auto rows = fhdrl::run_benchmark(trials, config, options);
  bar.finish();
  write_reports(a, rows, config, !a.no_figures && a.sweeps.empty());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "fhdrl_bench: " << last.done - last.skipped << " trials run, " << last.skipped << " already done, "
            << last.failed << " failed, in " << fhdrl::format_clock(wall) << "; table in " << a.out_dir << "/table.md"
            << (a.sweeps.empty() ? "" : ", ranking in " + a.out_dir + "/sweep.md") << "\n";
  // Exit 2 when any trial of the run failed or ended without completing (time limit, stuck): the
  // same rule as fhdrl_explore's.
  const bool all_completed = std::all_of(rows.begin(), rows.end(), [](const fhdrl::TrialRow& r) { return r.completed; });
  return last.failed > 0 || !all_completed ? fhdrl::app::kExitTrialsFailed : fhdrl::app::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "fhdrl_bench"};
  app.footer(fhdrl::app::exit_codes_help());
  BenchArgs args;
  add_options(app, args);
  return fhdrl::app::run(app, argc, argv, [&] { return args.merge.empty() ? run_trials(args) : merge_runs(args); });
}
