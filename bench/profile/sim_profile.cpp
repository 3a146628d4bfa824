// A fixed amount of simulator work for instruction-count profiles (valgrind --tool=callgrind), which
// Google Benchmark's time-based iteration counts cannot give:
//   fhdrl_sim_profile navenv N     N actions of BM_NavEnvStep's loop (resets included, as in training)
//   fhdrl_sim_profile navenv-random N  the same with uniform random actions in [-1, 1]^2, as
//                                  python/benchmarks/local_nav_throughput.py steps LocalNav-v0
//   fhdrl_sim_profile simsecond N  N simulated seconds of BM_SimSecond/0 (sim + mapper, willow_full)
// Prints a hash of what it computed, so two builds can be checked for the same results too.
#include <fhdrl/core/rng.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/learning/nav_env.hpp>
#include <fhdrl/learning/td3_training.hpp>
#include <fhdrl/mapping/log_odds_mapper.hpp>
#include <fhdrl/sim/simulation.hpp>
#include <fhdrl/sim/start_pose.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

namespace {

struct Hash {
  std::uint64_t h = 1469598103934665603ULL;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace fhdrl;
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s navenv|navenv-random|simsecond N\n", argv[0]);
    return 1;
  }
  const std::string mode = argv[1];
  const long n = std::atol(argv[2]);
  Hash hash;
  if (mode == "navenv" || mode == "navenv-random") {
    const bool random = mode == "navenv-random";
    NavEnv env{NavEnvConfig{}};
    std::uint64_t episode = 0;
    const float* obs = env.reset(training_episode_seed(1, episode));
    float action[2] = {0.0f, 0.3f};
    Rng actions(5);
    long resets = 0;
    for (long k = 0; k < n; ++k) {
      if (random)
        for (float& a : action) a = static_cast<float>(actions.uniform(-1.0, 1.0));
      const NavStep s = env.step(action);
      hash.add(s.obs, sizeof(float) * 28);
      hash.add(&s.reward, sizeof s.reward);
      if (s.outcome != EpisodeOutcome::Running) {
        obs = env.reset(training_episode_seed(1, ++episode));
        hash.add(obs, sizeof(float) * 28);
        ++resets;
      }
    }
    std::printf("%s %ld actions, %ld resets, hash %016llx\n", mode.c_str(), n, resets,
                static_cast<unsigned long long>(hash.h));
  } else if (mode == "simsecond") {
    const std::string path = std::string(FHDRL_SHARED_MAPS) + "/willow_full.yaml";
    if (!std::filesystem::exists(path)) {
      std::fprintf(stderr, "no %s\n", path.c_str());
      return 1;
    }
    const LoadedMap map = load_map(path);
    SimConfig cfg;
    cfg.obstacles.count = 6;
    Rng rng(42);
    Simulation sim(map.grid, cfg, random_start_pose(map.grid, RobotDescription{}, rng), 7);
    LogOddsMapper mapper(map.grid.geometry);
    const Twist command{0.26, 0.4};
    for (long s = 0; s < n; ++s)
      for (int k = 0; k < 100; ++k) {
        sim.step(command);
        if (sim.scan_ready()) {
          hash.add(sim.last_scan().ranges.data(), sizeof(float) * sim.last_scan().ranges.size());
          mapper.integrate(sim.last_scan(), sim.sensor_pose());
        }
      }
    const Pose2 p = sim.pose();
    hash.add(&p, sizeof p);
    std::printf("simsecond %ld s, %d collisions, hash %016llx\n", n, sim.collisions(),
                static_cast<unsigned long long>(hash.h));
  } else {
    std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
    return 1;
  }
  return 0;
}
