// The dynamic-obstacle shield's cost per action period, beside the actor's forward pass
// (BM_ActorForward) that it follows: one tracker update on a 360-beam scan of the training arena
// with 6 moving obstacles, and one filter() of a command, on episodes where it has threats to weigh.
#include <fhdrl/control/dynamic_shield.hpp>
#include <fhdrl/learning/nav_env.hpp>

#include <benchmark/benchmark.h>

#include <vector>

namespace {

using namespace fhdrl;

// Scans, poses and times of 100 actions of a robot driving a slow arc in the arena.
struct Recording {
  std::vector<LaserScan> scans;
  std::vector<Pose2> poses;
  std::vector<double> times;
};

const Recording& recording() {
  static const Recording r = [] {
    Recording rec;
    NavEnvConfig config;
    config.sim.obstacles.count = 6;
    NavEnv env(config);
    env.reset(evaluation_episode_seed(1, 0));
    const float action[2] = {0.0f, 0.1f};  // half speed, a gentle left turn
    for (int i = 0; i < 100; ++i) {
      const Simulation& sim = env.simulation();
      rec.scans.push_back(sim.last_scan());
      rec.poses.push_back(sim.pose());
      rec.times.push_back(sim.time());
      if (env.step(action).outcome != EpisodeOutcome::Running) env.reset(evaluation_episode_seed(1, i + 1));
    }
    return rec;
  }();
  return r;
}

// Arg 0: observe() only (tracking); 1: observe() + filter() of a full-speed command.
void BM_ShieldStep(benchmark::State& state) {
  const Recording& rec = recording();
  DynamicShield shield(DynamicShieldConfig{}, CommandLimits{});
  const bool filter = state.range(0) == 1;
  std::size_t i = 0;
  std::int64_t interventions = 0;
  for (auto _ : state) {
    if (i == rec.scans.size()) {
      i = 0;
      shield.reset();
    }
    shield.observe(rec.scans[i], rec.poses[i], rec.times[i]);
    if (filter) {
      const Twist out = shield.filter({0.26, 0.0}, rec.poses[i]);
      interventions += shield.intervened();
      benchmark::DoNotOptimize(out);
    }
    ++i;
  }
  state.counters["interventions/step"] =
      benchmark::Counter(static_cast<double>(interventions), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ShieldStep)->Arg(0)->Arg(1);

}  // namespace
