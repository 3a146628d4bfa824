// Simulation throughput: lidar scans and whole simulated seconds on a real map.
#include <fhdrl/core/rng.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/mapping/log_odds_mapper.hpp>
#include <fhdrl/sim/simulation.hpp>
#include <fhdrl/sim/start_pose.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>
#include <string>

namespace {

using namespace fhdrl;

// willow_full from the shared maps (large, cluttered SLAM map), else the first project map.
const std::optional<LoadedMap>& bench_map() {
  static const std::optional<LoadedMap> map = []() -> std::optional<LoadedMap> {
    const std::string shared = std::string(FHDRL_SHARED_MAPS) + "/willow_full.yaml";
    if (std::filesystem::exists(shared)) return load_map(shared);
    const std::filesystem::path own = std::filesystem::path(FHDRL_DATA_DIR) / "maps";
    if (std::filesystem::is_directory(own))
      for (const auto& entry : std::filesystem::directory_iterator(own))
        if (entry.path().extension() == ".yaml") return load_map(entry.path().string());
    return std::nullopt;
  }();
  return map;
}

Pose2 bench_start(const OccupancyGrid& grid) {
  Rng rng(42);
  return random_start_pose(grid, RobotDescription{}, rng);
}

// Arg 0: grid walk + per-obstacle tests (default); 1: b2World::RayCast through the broadphase.
void BM_Scan360(benchmark::State& state) {
  const auto& map = bench_map();
  if (!map) return state.SkipWithError("no map: FHDRL_SHARED_MAPS and FHDRL_DATA_DIR/maps are empty");
  SimConfig cfg;
  cfg.lidar.use_broadphase = state.range(0) == 1;
  cfg.obstacles.count = 6;
  Simulation sim(map->grid, cfg, bench_start(map->grid), 7);
  for (auto _ : state) benchmark::DoNotOptimize(sim.cast_scan().ranges.data());
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(cfg.lidar.use_broadphase ? "broadphase" : "grid walk");
}
BENCHMARK(BM_Scan360)->Arg(0)->Arg(1);

// One simulated second: 100 physics steps, 5 scans, 5 LogOddsMapper::integrate calls, 6 obstacles,
// the robot driving a constant turning command. items_per_second = simulated seconds per second.
// Arg 0: with the mapper; 1: sim alone (steps + scans).
void BM_SimSecond(benchmark::State& state) {
  const auto& map = bench_map();
  if (!map) return state.SkipWithError("no map: FHDRL_SHARED_MAPS and FHDRL_DATA_DIR/maps are empty");
  const bool with_mapper = state.range(0) == 0;
  SimConfig cfg;
  cfg.obstacles.count = 6;
  Simulation sim(map->grid, cfg, bench_start(map->grid), 7);
  LogOddsMapper mapper(map->grid.geometry);
  const Twist command{0.26, 0.4};
  for (auto _ : state) {
    for (int k = 0; k < 100; ++k) {
      sim.step(command);
      if (with_mapper && sim.scan_ready()) mapper.integrate(sim.last_scan(), sim.sensor_pose());
    }
  }
  benchmark::DoNotOptimize(mapper.grid().data.data());
  state.SetItemsProcessed(state.iterations());
  state.counters["collisions"] = sim.collisions();
  state.SetLabel(with_mapper ? "sim + mapper" : "sim only");
}
BENCHMARK(BM_SimSecond)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
