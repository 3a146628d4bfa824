// A* on a real map: a planner whose buffers are reused between calls (the exploration loop's path)
// against a fresh planner per call, which pays for allocating and clearing every buffer.
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/planning/astar.hpp>
#include <fhdrl/planning/inflation.hpp>

#include <benchmark/benchmark.h>

#include <deque>
#include <filesystem>
#include <string>
#include <vector>

namespace {

const char* const kAStarMap = "aws_small_house";

struct AStarCase {
  fhdrl::Costmap costmap;
  fhdrl::Cell start;
  fhdrl::Cell goal;
};

// Start: the traversable cell nearest the map centre; goal: the last cell a BFS from it reaches,
// so the query spans the free space the robot could actually explore.
bool make_case(const std::string& yaml, AStarCase& out) {
  if (!std::filesystem::exists(yaml)) return false;
  out.costmap = fhdrl::inflate(fhdrl::load_map(yaml).grid, fhdrl::InflationConfig{});
  const fhdrl::GridGeometry& g = out.costmap.geometry;
  const fhdrl::Cell centre{g.width / 2, g.height / 2};
  long best = -1;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      if (!fhdrl::Costmap::traversable(out.costmap.at({x, y}))) continue;
      const long d = static_cast<long>(x - centre.x) * (x - centre.x) + static_cast<long>(y - centre.y) * (y - centre.y);
      if (best < 0 || d < best) {
        best = d;
        out.start = {x, y};
      }
    }
  if (best < 0) return false;
  std::vector<char> seen(g.size(), 0);
  std::deque<fhdrl::Cell> queue{out.start};
  seen[g.index(out.start)] = 1;
  while (!queue.empty()) {
    out.goal = queue.front();
    queue.pop_front();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const fhdrl::Cell n{out.goal.x + dx, out.goal.y + dy};
        if (!g.contains(n) || seen[g.index(n)] || !fhdrl::Costmap::traversable(out.costmap.at(n))) continue;
        seen[g.index(n)] = 1;
        queue.push_back(n);
      }
  }
  return true;
}

void BM_AStar(benchmark::State& state, const std::string& name, bool reuse) {
  const std::string yaml = std::string(FHDRL_SHARED_MAPS) + "/" + name + ".yaml";
  AStarCase c;
  if (!make_case(yaml, c)) {
    state.SkipWithError(("shared map missing or has no free cell: " + yaml).c_str());
    return;
  }
  fhdrl::AStarPlanner planner;
  fhdrl::PlanResult result;
  for (auto _ : state) {
    if (reuse) {
      planner.plan(c.costmap, c.start, c.goal, result);
    } else {
      fhdrl::AStarPlanner fresh;
      fresh.plan(c.costmap, c.start, c.goal, result);
    }
    benchmark::DoNotOptimize(result.cost);
  }
  planner.plan(c.costmap, c.start, c.goal, result);
  state.counters["path_m"] = result.length_m;
  state.counters["expanded"] = static_cast<double>(planner.expanded());
  state.counters["cells"] = static_cast<double>(c.costmap.data.size());
}

const bool kRegistered = [] {
  benchmark::RegisterBenchmark((std::string("BM_AStar/") + kAStarMap).c_str(), BM_AStar, kAStarMap, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((std::string("BM_AStarFreshPlanner/") + kAStarMap).c_str(), BM_AStar, kAStarMap, false)
      ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
