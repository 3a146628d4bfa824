// BM_MapUpdate/<backend>: one 360-beam, 3.5 m scan integrated per iteration, cycling through
// scans pre-generated along a path in a real map (synthetic rooms when the shared maps are absent).
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/mapping/mapper.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>

#include "../tests/mapping/scan_fixture.hpp"

namespace {

struct MappingBenchData {
  fhdrl::OccupancyGrid truth;
  std::vector<fhdrl::Pose2> poses;
  std::vector<fhdrl::LaserScan> scans;
};

fhdrl::OccupancyGrid synthetic_rooms() {
  // 20 m x 20 m at 5 cm: a walled square split into four rooms by walls with wide doors.
  fhdrl::GridGeometry g{400, 400, 0.05, {-10.0, -10.0}};
  fhdrl::OccupancyGrid grid(g, fhdrl::OccupancyGrid::kFree);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const bool border = x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1;
      const bool inner = (x == 200 && (y < 150 || y > 170)) || (y == 200 && (x < 90 || x > 110));
      if (border || inner) grid.at({x, y}) = fhdrl::OccupancyGrid::kOccupied;
    }
  return grid;
}

const MappingBenchData& bench_data() {
  static const MappingBenchData data = [] {
    MappingBenchData d;
    const std::string yaml = std::string(FHDRL_SHARED_MAPS) + "/tb3_world.yaml";
    d.truth = std::filesystem::exists(yaml) ? fhdrl::load_map(yaml).grid : synthetic_rooms();
    d.poses = fhdrl::test::path_poses(d.truth, 50, 3);
    for (const fhdrl::Pose2& p : d.poses) d.scans.push_back(fhdrl::test::simulate_scan(d.truth, p, 360, 3.5));
    return d;
  }();
  return data;
}

void BM_MapUpdate(benchmark::State& state, const char* backend) {
  const MappingBenchData& d = bench_data();
  if (d.scans.empty()) {
    state.SkipWithError("no free path in the benchmark map");
    return;
  }
  auto mapper = fhdrl::make_mapper(backend, d.truth.geometry);
  std::size_t k = 0;
  for (auto _ : state) {
    mapper->integrate(d.scans[k], d.poses[k]);
    benchmark::DoNotOptimize(mapper->last_changed());
    k = (k + 1) % d.scans.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["beams_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 360.0, benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_MapUpdate, logodds, "logodds")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MapUpdate, octomap, "octomap")->Unit(benchmark::kMicrosecond);

}  // namespace
