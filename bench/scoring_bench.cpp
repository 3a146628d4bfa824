// The tour selector's cost against the number of viewpoints, beside nearest-frontier's on the same
// frontiers: a cold selector each iteration (no cached gains or distances), so each figure is the
// first selection's full cost — N information-gain casts, N − 1 bounded distance fields and the
// solve (Held–Karp for N <= 12, 2-opt/Or-opt beyond).
#include <fhdrl/core/rng.hpp>
#include <fhdrl/frontier/path_distance.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>

#include <benchmark/benchmark.h>

#include <vector>

namespace {

using namespace fhdrl;

// A 20 x 20 m room (0.05 m cells), free but for an unknown border band, with N single-cell
// frontiers at seeded free cells and the robot in the middle.
struct TourScene {
  Costmap costmap{GridGeometry{400, 400, 0.05, {0.0, 0.0}}, Costmap::kFreeSpace};
  Pose2 robot{10.0, 10.0, 0.0};
  PathDistanceField field;
  std::vector<Frontier> frontiers;

  explicit TourScene(int n) {
    for (int y = 0; y < 400; ++y)
      for (int x = 0; x < 400; ++x)
        if (x < 20 || y < 20 || x >= 380 || y >= 380) costmap.at({x, y}) = Costmap::kNoInformation;
    field.compute(costmap, robot.position());
    Rng rng(7);
    for (int k = 0; k < n; ++k) {
      const Cell c{25 + static_cast<int>(rng.uniform_int(350)), 25 + static_cast<int>(rng.uniform_int(350))};
      Frontier f;
      f.cells = {c};
      f.centroid = costmap.geometry.center(c);
      f.goal = f.centroid;
      f.goal_cell = c;
      f.path_distance_m = field.at(c);
      frontiers.push_back(f);
    }
  }
};

void BM_TourSelect(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TourScene scene(n);
  HeuristicConfig config;
  config.tour_max_viewpoints = n;
  config.tour_min_gain_m2 = 0.0;
  for (auto _ : state) {
    const auto selector = make_selector("tour", config);
    benchmark::DoNotOptimize(selector->select(scene.frontiers, {scene.costmap, scene.robot, &scene.field}));
  }
}
BENCHMARK(BM_TourSelect)->Arg(8)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);

void BM_NearestFrontierSelect(benchmark::State& state) {
  const TourScene scene(static_cast<int>(state.range(0)));
  const auto selector = make_selector("nf");
  for (auto _ : state)
    benchmark::DoNotOptimize(selector->select(scene.frontiers, {scene.costmap, scene.robot, &scene.field}));
}
BENCHMARK(BM_NearestFrontierSelect)->Arg(8)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);

}  // namespace
