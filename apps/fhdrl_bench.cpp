// fhdrl_bench: maps x methods x seeds of exploration trials on worker threads, resumable and
// shardable, with the paper-style table and figures; also merges shard directories and sweeps
// the FH heuristic's alpha, beta, gamma.
#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/benchmark.hpp>
#include <fhdrl/exploration/benchmark_figures.hpp>
#include <fhdrl/exploration/benchmark_table.hpp>
#include <fhdrl/exploration/controller_factory.hpp>
#include <fhdrl/exploration/exploration_config.hpp>
#include <fhdrl/io/atomic_file.hpp>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

namespace {

std::string fnv1a_hex(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// What decides a trial's outcome besides (map, method, seed): a resume into the same --out must
// use the same, or it would mix results of two settings.
std::string run_settings(const std::string& config_path, double time_limit_s, const std::string& weights) {
  std::ostringstream s;
  s << "{\"config\": " << json_string(config_path)
    << ", \"config_fnv1a\": " << json_string(config_path.empty() ? "" : fnv1a_hex(fhdrl::read_file(config_path)))
    << ", \"time_limit_s\": " << time_limit_s << ", \"weights\": " << json_string(weights)
    << ", \"weights_fnv1a\": "
    << json_string(weights.empty() || !std::filesystem::exists(weights) ? "" : fnv1a_hex(fhdrl::read_file(weights)))
    << "}\n";
  return s.str();
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, sep);)
    if (!part.empty()) out.push_back(part);
  return out;
}

std::string clock_text(double s) {
  if (s < 0) return "--:--";
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

// A bar redrawn in place on a terminal; nothing otherwise.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  void update(const fhdrl::BenchmarkProgress& p) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (p.done < p.total && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const int width = 30;
    const int filled = p.total > 0 ? p.done * width / p.total : width;
    std::fprintf(stderr, "\r[%-30s] %d/%d done  %d running  %d failed  elapsed %s  ETA %s ",
                 std::string(static_cast<std::size_t>(filled), '#').c_str(), p.done, p.total, p.running, p.failed,
                 clock_text(p.elapsed_s).c_str(), clock_text(p.eta_s).c_str());
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (enabled_ && drawn_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

// table.md, table.csv, figures, and the sweep ranking when the rows hold sweep settings.
void write_reports(const std::vector<fhdrl::TrialRow>& rows, const std::string& out, bool figures) {
  const auto methods = fhdrl::methods_in(rows);
  const auto maps = fhdrl::maps_in(rows);
  const auto stats = fhdrl::summarize_trials(rows, methods, maps);
  fhdrl::write_file_atomically(out + "/table.md", fhdrl::table_markdown(stats, methods, maps));
  fhdrl::write_file_atomically(out + "/table.csv", fhdrl::table_csv(stats));
  bool sweep = false;
  for (const auto& r : rows) sweep = sweep || fhdrl::parse_sweep_method_name(r.method).has_value();
  if (sweep) {
    fhdrl::write_file_atomically(out + "/sweep.md", fhdrl::sweep_markdown(rows));
    fhdrl::write_file_atomically(out + "/sweep.csv", fhdrl::sweep_csv(rows));
  }
  if (figures) fhdrl::write_benchmark_figures(rows, out);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs exploration trials for every map x method x seed on worker threads and writes the paper-style\n"
      "comparison table (table.md, table.csv) and figures (figures/*.png).\n\n"
      "Methods: fh (FH w/o DRL: selector fh + classical controller), fh-td3 (FH w/ DRL: selector fh + td3),\n"
      "nf, cfe, gdae, fh-as-coded (each its selector + classical). --seeds N runs seeds 1..N; the start pose\n"
      "of a seed comes from default_start_pose, so every method starts from the same pose on a map.\n\n"
      "Output DIR/: trials.csv (one row per finished trial, appended at once, so an interrupted run loses\n"
      "nothing and a rerun skips what is done), trials/<map>/<method>/seed_<n>/{summary.json,timeline.csv,\n"
      "trajectory.csv}, table.md, table.csv, figures/. A trial that throws is a row with status failed.\n\n"
      "Shards: --shard I/N (1-based) runs jobs I-1, I-1+N, ... of the list sorted by (map, method, seed);\n"
      "combine shard directories with --merge DIR1,DIR2 --out D (duplicates must agree).\n\n"
      "Sweep: --sweep alpha=1.0:1.6:2.5,beta=3:4.9:8,gamma=0.2:0.4:0.5 (or one --sweep per parameter) runs\n"
      "selector fh with every combination and writes DIR/sweep.md and sweep.csv ranked by mean time.\n\n"
      "Example:\n  fhdrl_bench --maps data/maps/scenario1.yaml,data/maps/scenario2.yaml --methods fh,nf --seeds 3 --out out/b"};
  std::string maps_text, methods_text = "nf,cfe,gdae,fh,fh-td3,fh-as-coded", shard_text, config_path, out_dir, merge_text, weights;
  std::vector<std::string> sweep_texts;
  int seeds = 10;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::optional<double> time_limit;
  bool retry_failed = false, no_figures = false;
  app.add_option("--maps", maps_text, "comma-separated map_server YAML files");
  app.add_option("--methods", methods_text, "comma-separated methods")->capture_default_str();
  app.add_option("--seeds", seeds, "run seeds 1..N")->capture_default_str();
  app.add_option("--jobs", jobs, "worker threads [default: hardware concurrency]");
  app.add_option("--shard", shard_text, "run only slice I of N (1-based, I/N) of the sorted trial list");
  app.add_option("--config", config_path, "YAML overriding the exploration defaults");
  app.add_option("--time-limit", time_limit, "simulated seconds per trial before giving up [default 10800]");
  app.add_option("--weights", weights, "TD3 actor (safetensors) for fh-td3 [default: the shipped one]");
  app.add_option("--sweep", sweep_texts, "NAME=V1:V2:...[,NAME=...] over alpha, beta, gamma (replaces --methods)");
  app.add_option("--merge", merge_text, "comma-separated run directories to merge into --out");
  app.add_flag("--retry-failed", retry_failed, "rerun trials recorded as failed");
  app.add_flag("--no-figures", no_figures, "skip the PNG figures");
  app.add_option("--out", out_dir, "output directory")->required();
  CLI11_PARSE(app, argc, argv);

  try {
    if (!merge_text.empty()) {
      const auto rows = fhdrl::merge_benchmark_dirs(split(merge_text, ','), out_dir);
      write_reports(rows, out_dir, !no_figures);
      std::cerr << "merged " << rows.size() << " trials into " << out_dir << "/ (trials.csv, table.md, figures/)\n";
      return 0;
    }
    const auto map_paths = split(maps_text, ',');
    if (map_paths.empty()) throw fhdrl::ParameterError("--maps", "needs at least one map YAML");
    for (const auto& p : map_paths)
      if (!std::filesystem::exists(p)) throw fhdrl::FileError(p, "no such map file (--maps)");

    fhdrl::ExplorationConfig config;
    if (!config_path.empty()) config = fhdrl::load_exploration_config(config_path);
    if (time_limit) config.loop.time_limit_s = *time_limit;
    config.validate();

    std::vector<fhdrl::BenchmarkMethod> methods;
    if (!sweep_texts.empty()) {
      std::vector<fhdrl::SweepAxis> axes;
      for (const auto& t : sweep_texts)
        for (auto& a : fhdrl::parse_sweep(t)) axes.push_back(a);
      methods = fhdrl::sweep_methods(axes, config.heuristic);
    } else {
      for (const auto& name : split(methods_text, ',')) methods.push_back(fhdrl::benchmark_method(name));
      if (methods.empty()) throw fhdrl::ParameterError("--methods", "needs at least one method");
    }
    auto trials = fhdrl::plan_trials(map_paths, methods, seeds);
    if (!shard_text.empty()) {
      const auto [index, count] = fhdrl::parse_shard(shard_text);
      trials = fhdrl::shard_trials(trials, index, count);
    }

    const bool uses_td3 = std::any_of(methods.begin(), methods.end(),
                                      [](const fhdrl::BenchmarkMethod& m) { return m.controller == "td3"; });
    if (uses_td3 && weights.empty()) {
      // The shipped actor, resolved here (as fhdrl_explore does) so that settings.txt can hash it.
      weights = fhdrl::default_weights_path(FHDRL_DATA_DIR);
      if (!std::filesystem::exists(weights)) weights.clear();  // the library's own fallbacks
    }

    ProgressBar bar(isatty(fileno(stderr)) != 0);
    fhdrl::BenchmarkOptions options;
    options.out_dir = out_dir;
    options.jobs = jobs;
    options.retry_failed = retry_failed;
    options.td3_weights = weights;
    options.settings = run_settings(config_path, config.loop.time_limit_s, uses_td3 ? weights : "");
    fhdrl::BenchmarkProgress last;
    options.on_progress = [&](const fhdrl::BenchmarkProgress& p) {
      last = p;
      bar.update(p);
    };
    const auto start = std::chrono::steady_clock::now();
    const auto rows = fhdrl::run_benchmark(trials, config, options);
    bar.finish();
    write_reports(rows, out_dir, !no_figures && sweep_texts.empty());
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "fhdrl_bench: " << last.done - last.skipped << " trials run, " << last.skipped << " already done, "
              << last.failed << " failed, in " << clock_text(wall) << "; table in " << out_dir << "/table.md"
              << (sweep_texts.empty() ? "" : ", ranking in " + out_dir + "/sweep.md") << "\n";
    return last.failed > 0 ? 2 : 0;
  } catch (const fhdrl::Error& e) {
    std::cerr << "fhdrl_bench: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "fhdrl_bench: unexpected error: " << e.what() << "\n";
    return 1;
  }
}
