// nn micro-benchmarks: the shipped actor's single-observation forward (Eigen) beside the same
// network in plain nested loops (the baseline), and one full TD3 update.
#include <fhdrl/learning/td3.hpp>
#include <fhdrl/nn/mlp_io.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace {

using fhdrl::Mlp;

// weights/td3_actor.safetensors when it exists, else a seeded init of the TD3 default actor.
Mlp shipped_actor() {
  const std::string path = std::string(FHDRL_DATA_DIR) + "/../weights/td3_actor.safetensors";
  if (std::filesystem::exists(path)) return fhdrl::load_mlp(path);
  const fhdrl::Td3Config config;
  fhdrl::Rng rng(42);
  fhdrl::Td3 td3(config, rng);
  return td3.actor();
}

std::vector<float> observation(int n) {
  fhdrl::Rng rng(7);
  std::vector<float> obs(static_cast<std::size_t>(n));
  for (auto& v : obs) v = static_cast<float>(rng.uniform());
  return obs;
}

void BM_ActorForward(benchmark::State& state) {
  Mlp actor = shipped_actor();
  const auto obs = observation(actor.input_size());
  std::vector<float> action(static_cast<std::size_t>(actor.output_size()));
  for (auto _ : state) {
    actor.forward(obs.data(), action.data());
    benchmark::DoNotOptimize(action.data());
    benchmark::ClobberMemory();
  }
  state.counters["params"] = static_cast<double>(actor.parameter_count());
}
BENCHMARK(BM_ActorForward);

// The same network with textbook loops over row-major weights, no Eigen.
void BM_ActorForwardNaive(benchmark::State& state) {
  const Mlp actor = shipped_actor();
  struct Layer {
    int in, out;
    std::vector<float> w, b;
    fhdrl::Activation act;
  };
  std::vector<Layer> layers;
  std::size_t widest = 0;
  for (int l = 0; l < actor.layer_count(); ++l) {
    const auto& src = actor.layer(l);
    Layer dst{static_cast<int>(src.weight.cols()), static_cast<int>(src.weight.rows()), {}, {}, src.activation};
    for (int r = 0; r < dst.out; ++r)
      for (int c = 0; c < dst.in; ++c) dst.w.push_back(src.weight(r, c));
    dst.b.assign(src.bias.data(), src.bias.data() + dst.out);
    widest = std::max({widest, static_cast<std::size_t>(dst.in), static_cast<std::size_t>(dst.out)});
    layers.push_back(std::move(dst));
  }
  const auto obs = observation(actor.input_size());
  std::vector<float> a(widest), b(widest);
  for (auto _ : state) {
    std::copy(obs.begin(), obs.end(), a.begin());
    for (const Layer& layer : layers) {
      for (int r = 0; r < layer.out; ++r) {
        float sum = layer.b[static_cast<std::size_t>(r)];
        const float* row = layer.w.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(layer.in);
        for (int c = 0; c < layer.in; ++c) sum += row[c] * a[static_cast<std::size_t>(c)];
        switch (layer.act.kind) {
          case fhdrl::ActivationKind::Relu: sum = std::max(sum, 0.0f); break;
          case fhdrl::ActivationKind::LeakyRelu: sum = sum > 0.0f ? sum : layer.act.slope * sum; break;
          case fhdrl::ActivationKind::Tanh: sum = std::tanh(sum); break;
          case fhdrl::ActivationKind::Identity: break;
        }
        b[static_cast<std::size_t>(r)] = sum;
      }
      std::swap(a, b);
    }
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ActorForwardNaive);

void BM_Td3Update(benchmark::State& state) {
  fhdrl::Td3Config config;  // shipped architecture: 364 -> 6 x 256 -> 2 actor, 366 -> 3 x 256 -> 1 critics
  config.batch_size = static_cast<int>(state.range(0));
  config.buffer_capacity = 4096;
  fhdrl::Rng rng(1);
  fhdrl::Td3 td3(config, rng);
  std::vector<float> s(364), s2(364), a(2);
  for (std::size_t i = 0; i < config.buffer_capacity; ++i) {
    for (auto& v : s) v = static_cast<float>(rng.uniform());
    for (auto& v : s2) v = static_cast<float>(rng.uniform());
    for (auto& v : a) v = static_cast<float>(rng.uniform(-1, 1));
    td3.add_transition(s.data(), a.data(), static_cast<float>(rng.normal()), s2.data(), rng.uniform() < 0.01);
  }
  // Every second call also updates the actor (policy_delay 2): the mean covers both kinds.
  for (auto _ : state) benchmark::DoNotOptimize(td3.update(rng));
}
BENCHMARK(BM_Td3Update)->Arg(128)->Unit(benchmark::kMillisecond);

}  // namespace
