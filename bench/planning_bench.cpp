// Costmap inflation on a real map: the reused CostmapInflater (the exploration loop's path)
// against the one-shot free function that rebuilds its scratch every call.
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/planning/inflation.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace {

const char* const kInflateMap = "tb3_world";

std::string shared_map_yaml(const std::string& name) { return std::string(FHDRL_SHARED_MAPS) + "/" + name + ".yaml"; }

void BM_Inflate(benchmark::State& state, const std::string& name, bool reuse) {
  const std::string yaml = shared_map_yaml(name);
  if (!std::filesystem::exists(yaml)) {
    state.SkipWithError(("shared map missing: " + yaml).c_str());
    return;
  }
  const fhdrl::OccupancyGrid grid = fhdrl::load_map(yaml).grid;
  const fhdrl::InflationConfig config;
  fhdrl::CostmapInflater inflater(config);
  fhdrl::Costmap out;
  for (auto _ : state) {
    if (reuse) {
      inflater.inflate(grid, out);
    } else {
      fhdrl::inflate(grid, config, out);
    }
    benchmark::DoNotOptimize(out.data.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(grid.data.size()));
  state.counters["cells"] = static_cast<double>(grid.data.size());
}

const bool kRegistered = [] {
  benchmark::RegisterBenchmark((std::string("BM_Inflate/") + kInflateMap).c_str(), BM_Inflate, kInflateMap, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((std::string("BM_InflateOneShot/") + kInflateMap).c_str(), BM_Inflate, kInflateMap,
                               false)
      ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
