// Frontier detection against the memory-bound floor: one read pass over the same grid bytes.
#include <fhdrl/core/rng.hpp>
#include <fhdrl/frontier/frontier_cells.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>
#include <fhdrl/frontier/incremental_frontiers.hpp>
#include <fhdrl/mapping/log_odds_mapper.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <map>
#include <numeric>

#include "../tests/mapping/scan_fixture.hpp"

namespace {

using namespace fhdrl;

constexpr int kRoom = 40;  // cells per room side (2 m at 0.05 m)

// Rooms on a lattice; each is known (free, with walls on some sides and door gaps) or unknown with
// probability 1/2, and some known rooms hold an unknown pocket, so frontiers of many sizes and
// shapes appear. Deterministic for a given seed.
OccupancyGrid room_world(int n, std::uint64_t seed) {
  OccupancyGrid grid(GridGeometry{n, n, 0.05, {0.0, 0.0}}, OccupancyGrid::kUnknown);
  Rng rng(seed);
  for (int ry = 0; ry * kRoom < n; ++ry)
    for (int rx = 0; rx * kRoom < n; ++rx) {
      if (rng.uniform() < 0.5) continue;
      const int x0 = rx * kRoom, y0 = ry * kRoom;
      const int x1 = std::min(n, x0 + kRoom), y1 = std::min(n, y0 + kRoom);
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) grid.at({x, y}) = OccupancyGrid::kFree;
      const bool wall_bottom = rng.uniform() < 0.5, wall_left = rng.uniform() < 0.5;
      const int door = 10 + static_cast<int>(rng.uniform_int(20));
      for (int x = x0; x < x1; ++x)
        if (wall_bottom && (x < x0 + door || x >= x0 + door + 16)) grid.at({x, y0}) = OccupancyGrid::kOccupied;
      for (int y = y0; y < y1; ++y)
        if (wall_left && (y < y0 + door || y >= y0 + door + 16)) grid.at({x0, y}) = OccupancyGrid::kOccupied;
      if (rng.uniform() < 0.3) {
        const int px = x0 + 8 + static_cast<int>(rng.uniform_int(20)), py = y0 + 8 + static_cast<int>(rng.uniform_int(20));
        for (int y = py; y < std::min(n, py + 8); ++y)
          for (int x = px; x < std::min(n, px + 8); ++x) grid.at({x, y}) = OccupancyGrid::kUnknown;
      }
    }
  return grid;
}

const OccupancyGrid& world(int n) {
  static std::map<int, OccupancyGrid> worlds;  // built once per size
  auto it = worlds.find(n);
  if (it == worlds.end()) it = worlds.emplace(n, room_world(n, 42)).first;
  return it->second;
}

void BM_GridPass(benchmark::State& state) {
  const OccupancyGrid& grid = world(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    long sum = std::accumulate(grid.data.begin(), grid.data.end(), 0L);
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(grid.data.size()));
}
BENCHMARK(BM_GridPass)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);

void BM_FrontierCells(benchmark::State& state) {
  const OccupancyGrid& grid = world(static_cast<int>(state.range(0)));
  std::vector<std::uint8_t> mask;
  for (auto _ : state) {
    detect_frontier_cells(grid, mask);
    benchmark::DoNotOptimize(mask.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(grid.data.size()));
}
BENCHMARK(BM_FrontierCells)->Arg(2000)->Unit(benchmark::kMicrosecond);

// Detection + clustering (cells, centroid, farthest, radius, length), no goal search.
void BM_FrontierDetect(benchmark::State& state) {
  const OccupancyGrid& grid = world(static_cast<int>(state.range(0)));
  FrontierDetector det;
  std::size_t frontiers = 0;
  for (auto _ : state) {
    frontiers = det.cluster(grid).size();
    benchmark::DoNotOptimize(frontiers);
  }
  state.counters["frontiers"] = static_cast<double>(frontiers);
  state.counters["frontier_cells"] = static_cast<double>(
      std::count_if(det.mask().begin(), det.mask().end(), [](std::uint8_t v) { return v != 0; }));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(grid.data.size()));
}
BENCHMARK(BM_FrontierDetect)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);

// A robot exploring the same lattice of rooms, every room known to the world (the unknown rooms
// and pockets of room_world made free, so walls and doors stay): 360-beam, 3.5 m scans taken along
// the longest path from the centre, about 5 cm apart (one scan of a robot at 0.25 m/s and 5 Hz).
struct ScanSequence {
  OccupancyGrid truth;
  std::vector<Pose2> poses;
  std::vector<LaserScan> scans;
};

const ScanSequence& scan_sequence(int n) {
  static const ScanSequence s = [n] {
    ScanSequence seq;
    seq.truth = room_world(n, 42);
    for (auto& v : seq.truth.data)
      if (v == OccupancyGrid::kUnknown) v = OccupancyGrid::kFree;
    seq.poses = test::path_poses(seq.truth, 4000, 3);
    seq.poses.resize(std::min<std::size_t>(seq.poses.size(), 1500));
    for (const Pose2& p : seq.poses) seq.scans.push_back(test::simulate_scan(seq.truth, p, 360, 3.5));
    return seq;
  }();
  return s;
}

// IncrementalFrontierDetector::update() after one scan, from the mapper's changed rectangle, on an
// n x n grid: the scans of scan_sequence() integrated one by one into a log-odds map (not timed),
// the frontiers updated after each (timed). Restarts from an unknown map after the last scan.
void BM_FrontierUpdate(benchmark::State& state) {
  const ScanSequence& seq = scan_sequence(static_cast<int>(state.range(0)));
  const GridGeometry& g = seq.truth.geometry;
  std::unique_ptr<LogOddsMapper> mapper;
  IncrementalFrontierDetector incremental;
  std::size_t k = seq.scans.size();
  double changed_cells = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    if (k == seq.scans.size()) {
      mapper = std::make_unique<LogOddsMapper>(g);
      incremental.reset(mapper->grid());
      k = 0;
    }
    mapper->integrate(seq.scans[k], seq.poses[k]);
    const CellRect changed = mapper->last_changed();
    changed_cells += static_cast<double>(changed.empty() ? 0 : (changed.x1 - changed.x0) * (changed.y1 - changed.y0));
    ++k;
    state.ResumeTiming();
    incremental.update(mapper->grid(), changed);
    benchmark::DoNotOptimize(incremental.size());
  }
  state.counters["frontiers"] = static_cast<double>(incremental.size());
  state.counters["rect_cells"] = changed_cells / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FrontierUpdate)->Arg(2000)->Unit(benchmark::kMicrosecond);

// Full detect(): clustering plus the path-distance field from the robot and the goal points.
void BM_FrontierGoals(benchmark::State& state) {
  const OccupancyGrid& grid = world(static_cast<int>(state.range(0)));
  Costmap cm(grid.geometry);
  for (std::size_t i = 0; i < grid.data.size(); ++i) {
    const CellState s = OccupancyGrid::classify(grid.data[i]);
    cm.data[i] = s == CellState::Free ? Costmap::kFreeSpace
                                      : (s == CellState::Occupied ? Costmap::kLethal : Costmap::kNoInformation);
  }
  Pose2 robot;
  for (std::size_t i = 0; i < grid.data.size(); ++i)
    if (cm.data[i] == Costmap::kFreeSpace) {
      robot = Pose2{grid.geometry.center(grid.geometry.cell(i)).x(), grid.geometry.center(grid.geometry.cell(i)).y(), 0.0};
      break;
    }
  FrontierDetector det;
  std::size_t reachable = 0;
  for (auto _ : state) {
    const auto fs = det.detect(grid, cm, robot);
    reachable = 0;
    for (const auto& f : fs) reachable += f.reachable() ? 1 : 0;
    benchmark::DoNotOptimize(reachable);
  }
  state.counters["reachable"] = static_cast<double>(reachable);
}
BENCHMARK(BM_FrontierGoals)->Arg(2000)->Unit(benchmark::kMillisecond);

}  // namespace
