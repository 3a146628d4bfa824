// TD3 policy pieces: observation building, one controller step, one training-environment step.
#include <fhdrl/control/policy_observation.hpp>
#include <fhdrl/control/td3_controller.hpp>
#include <fhdrl/learning/nav_env.hpp>
#include <fhdrl/learning/td3_training.hpp>

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

fhdrl::LaserScan bench_scan() {
  fhdrl::LaserScan s;
  s.angle_increment = 2.0 * M_PI / 360.0;
  s.ranges.resize(360);
  for (int i = 0; i < 360; ++i) s.ranges[static_cast<std::size_t>(i)] = 1.0f + 0.5f * std::sin(0.1f * i);
  return s;
}

void BM_PolicyObservationBuild(benchmark::State& state) {
  fhdrl::PolicyObservation builder;
  const fhdrl::LaserScan scan = bench_scan();
  float obs[28];
  for (auto _ : state) {
    builder.build(scan, fhdrl::Pose2{0.0, 0.0, 0.3}, fhdrl::Vec2(2.0, 1.0), fhdrl::Twist{0.1, 0.2}, obs);
    benchmark::DoNotOptimize(obs);
  }
}
BENCHMARK(BM_PolicyObservationBuild);

// One policy action per call (the time advances by a scan period each time), no costmap.
void BM_Td3ControllerAct(benchmark::State& state) {
  fhdrl::Rng rng(1);
  fhdrl::Mlp actor({28, 128, 128, 2}, {fhdrl::Activation::relu(), fhdrl::Activation::relu(), fhdrl::Activation::tanh()},
                   rng);
  fhdrl::Td3ControllerConfig config;
  config.rotate_to_heading_angle = 0.0;
  fhdrl::Td3Controller controller(actor, fhdrl::PolicyObservation().metadata(), config, "bench");
  controller.set_path({fhdrl::Vec2(0, 0), fhdrl::Vec2(5, 0)});
  const fhdrl::LaserScan scan = bench_scan();
  fhdrl::ControlInput in;
  in.scan = &scan;
  for (auto _ : state) {
    in.time += 0.2;
    benchmark::DoNotOptimize(controller.compute(in));
  }
}
BENCHMARK(BM_Td3ControllerAct);

// One 0.2 s environment step (20 physics steps, one scan) with 6 dynamic obstacles.
void BM_NavEnvStep(benchmark::State& state) {
  fhdrl::NavEnv env{fhdrl::NavEnvConfig{}};
  std::uint64_t episode = 0;
  env.reset(fhdrl::training_episode_seed(1, episode));
  const float action[2] = {0.0f, 0.3f};  // slow arcs: episodes last long enough to measure steps
  for (auto _ : state) {
    const fhdrl::NavStep s = env.step(action);
    if (s.outcome != fhdrl::EpisodeOutcome::Running) {
      state.PauseTiming();
      env.reset(fhdrl::training_episode_seed(1, ++episode));
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_NavEnvStep);

}  // namespace
