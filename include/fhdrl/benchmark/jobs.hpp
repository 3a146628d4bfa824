#pragma once
/// What a benchmark runs: the methods (a frontier selector with a local controller), the trial
/// jobs (maps x methods x seeds), deterministic shards of them and where each trial's files go.
#include <fhdrl/exploration/controller_factory.hpp>
#include <fhdrl/scoring/heuristic_config.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace fhdrl {

/// A benchmark method: a frontier selector with a local controller.
struct BenchmarkMethod {
  std::string name;        ///< "fh", "fh-td3", "nf", "cfe", "gdae", "fh-as-coded" or a sweep name
  std::string selector;    ///< make_selector() name
  ControllerKind controller = ControllerKind::Classical;  ///< the trials.csv column is to_string() of it
  std::optional<HeuristicConfig> heuristic;  ///< overrides the config's heuristic (sweeps)
};

/// The six named methods, in the paper's table order: nf, cfe, gdae, fh, fh-td3, fh-as-coded.
std::vector<std::string> benchmark_method_names();
/// The method of that name (fh = selector fh + classical, fh-td3 = selector fh + td3, the others
/// their selector + classical); sweep names (see sweep_method_name) too. Throws ParameterError
/// (field "--methods") naming the valid names.
BenchmarkMethod benchmark_method(const std::string& name);

/// One trial to run. `map` is the key in tables and paths (the YAML's file stem).
struct TrialJob {
  std::string map;
  std::string map_path;
  BenchmarkMethod method;
  std::uint64_t seed = 1;
};

/// What names one trial in a run: (map, method, seed).
using TrialKey = std::tuple<std::string, std::string, std::uint64_t>;
/// The key of a job.
TrialKey trial_key(const TrialJob& job);

/// Every (map, method, seed) for seeds 1..seeds, sorted by (map, method, seed). Map keys are the
/// YAML stems; two maps with one stem are a ParameterError (field "--maps").
std::vector<TrialJob> plan_trials(const std::vector<std::string>& map_paths, const std::vector<BenchmarkMethod>& methods,
                                  int seeds);

/// A deterministic slice: shard `index` (1-based, 1..count) of `count` takes sorted jobs
/// index-1, index-1+count, ... Shards are disjoint and together hold every job.
std::vector<TrialJob> shard_trials(const std::vector<TrialJob>& jobs, int index, int count);
/// Parses "I/N" (1 <= I <= N); throws ParameterError (field "--shard") otherwise.
std::pair<int, int> parse_shard(const std::string& text);

/// DIR/trials/<map>/<method>/seed_<n>: where one trial's files live in a run directory.
std::string trial_dir(const std::string& out_dir, const std::string& map, const std::string& method, std::uint64_t seed);

}  // namespace fhdrl
