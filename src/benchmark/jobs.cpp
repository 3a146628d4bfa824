#include <fhdrl/benchmark/jobs.hpp>
#include <fhdrl/benchmark/sweeps.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

namespace fhdrl {

std::vector<std::string> benchmark_method_names() {
  // The paper's six first, in the paper's table order, then every other selector and its -td3 twin.
  std::vector<std::string> names{"nf", "cfe", "gdae", "fh", "fh-td3", "fh-as-coded"};
  for (const std::string& selector : selector_names())
    for (const std::string& name : {selector, selector + "-td3"})
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  return names;
}

// SELECTOR (classical controller) or SELECTOR-td3 for every selector; fh-w<...> sweep names.
BenchmarkMethod benchmark_method(const std::string& name) {
  const std::vector<std::string> selectors = selector_names();
  auto is_selector = [&](const std::string& s) { return std::find(selectors.begin(), selectors.end(), s) != selectors.end(); };
  if (is_selector(name)) return {name, name, ControllerKind::Classical, std::nullopt};
  const std::string suffix = "-td3";
  if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
    const std::string selector = name.substr(0, name.size() - suffix.size());
    if (is_selector(selector)) return {name, selector, ControllerKind::Td3, std::nullopt};
  }
  if (auto h = parse_sweep_method_name(name)) return {name, "fh", ControllerKind::Classical, h};
  throw ParameterError("--methods", "unknown method '" + name + "'; valid: " + join(benchmark_method_names(), ", "));
}

TrialKey trial_key(const TrialJob& job) { return {job.map, job.method.name, job.seed}; }

std::vector<TrialJob> plan_trials(const std::vector<std::string>& map_paths, const std::vector<BenchmarkMethod>& methods,
                                  int seeds) {
  require(seeds >= 1, "--seeds", ">= 1", seeds);
  std::map<std::string, std::string> stems;
  std::vector<TrialJob> jobs;
  for (const std::string& path : map_paths) {
    const std::string stem = std::filesystem::path(path).stem().string();
    const auto [it, fresh] = stems.emplace(stem, path);
    if (!fresh) {
      if (it->second == path) throw ParameterError("--maps", "lists '" + path + "' twice");
      throw ParameterError("--maps", "'" + path + "' and '" + it->second + "' share the key '" + stem + "'");
    }
    for (const BenchmarkMethod& m : methods)
      for (int s = 1; s <= seeds; ++s) jobs.push_back({stem, path, m, static_cast<std::uint64_t>(s)});
  }
  std::sort(jobs.begin(), jobs.end(), [](const TrialJob& a, const TrialJob& b) { return trial_key(a) < trial_key(b); });
  jobs.erase(std::unique(jobs.begin(), jobs.end(),
                         [](const TrialJob& a, const TrialJob& b) { return trial_key(a) == trial_key(b); }),
             jobs.end());
  return jobs;
}

std::vector<TrialJob> shard_trials(const std::vector<TrialJob>& jobs, int index, int count) {
  require(count >= 1, "--shard", "N >= 1", count);
  require(index >= 1 && index <= count, "--shard", "I in 1..N", index);
  std::vector<TrialJob> out;
  for (std::size_t i = static_cast<std::size_t>(index - 1); i < jobs.size(); i += static_cast<std::size_t>(count))
    out.push_back(jobs[i]);
  return out;
}

std::pair<int, int> parse_shard(const std::string& text) {
  int i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &i, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || i < 1 || i > n)
    throw ParameterError("--shard", "expected I/N with 1 <= I <= N (e.g. 2/4), got '" + text + "'");
  return {i, n};
}

std::string trial_dir(const std::string& out_dir, const std::string& map, const std::string& method, std::uint64_t seed) {
  return out_dir + "/trials/" + map + "/" + method + "/seed_" + std::to_string(seed);
}

}  // namespace fhdrl
