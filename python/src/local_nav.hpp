#pragma once
// LocalNav: fhdrl_train's NavEnv with the episode-seed stream a Gymnasium env needs, and a pool of
// them stepped together on worker threads (the native vector env).
#include <fhdrl/learning/nav_env.hpp>
#include <fhdrl/learning/td3_training_config.hpp>

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace fhdrl::python {

/// fhdrl_train's config from a file and YAML override text (maps loaded), validated.
Td3TrainingConfig load_training_config(const std::optional<std::string>& path,
                                       const std::optional<std::string>& overrides_yaml);

/// One NavEnv. Episode k after a reset with seed s is training_episode_seed(s, k): the episodes
/// fhdrl_train trains on when seeded s.
class LocalNav {
 public:
  explicit LocalNav(const Td3TrainingConfig& config) : env_(std::make_unique<NavEnv>(config.env)) {}

  int obs_dim() const { return env_->obs_dim(); }
  /// Starts the episode of that seed.
  const float* reset(std::uint64_t episode_seed) {
    ended_ = false;
    return env_->reset(episode_seed);
  }
  /// Restarts the seed stream at `seed` and starts its first episode.
  const float* reset_stream(std::uint64_t seed) {
    stream_seed_ = seed;
    episode_ = 0;
    return reset_next();
  }
  /// The stream's next episode.
  const float* reset_next() { return reset(training_episode_seed(stream_seed_, episode_++)); }
  /// One action period; Error when the episode has ended (reset first).
  NavStep step(const float* action);
  bool ended() const { return ended_; }
  const NavEnv& env() const { return *env_; }
  std::map<std::string, std::string> actor_metadata() const {
    return env_->observation().metadata(env_->config().sim.lidar.beams);
  }

 private:
  std::unique_ptr<NavEnv> env_;
  std::uint64_t stream_seed_ = 0;
  std::uint64_t episode_ = 0;
  bool ended_ = true;
};

/// n LocalNavs stepped together; an ended episode restarts at the next step() (Gymnasium's
/// "next_step" autoreset), so sub-env i gives the transitions of a single env reset with seed s_i.
class LocalNavVector {
 public:
  /// threads <= 0: one per core, at most n.
  LocalNavVector(const Td3TrainingConfig& config, int n, int threads);
  ~LocalNavVector();
  LocalNavVector(const LocalNavVector&) = delete;
  LocalNavVector& operator=(const LocalNavVector&) = delete;

  int size() const { return static_cast<int>(envs_.size()); }
  int obs_dim() const { return obs_dim_; }
  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  /// Restarts every stream, sub-env i at seeds[i]; fills obs().
  void reset(const std::vector<std::uint64_t>& seeds);
  /// One action (2 floats per env, row-major n x 2) for every env; fills obs(), rewards(), ...
  void step(const float* actions);

  const std::vector<float>& obs() const { return obs_; }
  const std::vector<double>& rewards() const { return rewards_; }
  const std::vector<std::uint8_t>& terminated() const { return terminated_; }
  const std::vector<std::uint8_t>& truncated() const { return truncated_; }
  const std::vector<std::string>& outcomes() const { return outcomes_; }

 private:
  void step_one(int i, const float* action);
  void run_parallel(const std::function<void(int)>& work);
  void worker_loop(int worker);

  std::vector<std::unique_ptr<LocalNav>> envs_;
  std::vector<std::uint8_t> needs_reset_;
  int obs_dim_ = 0;
  std::vector<float> obs_;
  std::vector<double> rewards_;
  std::vector<std::uint8_t> terminated_, truncated_;
  std::vector<std::string> outcomes_;

  // The pool: worker w (and the calling thread as the last one) runs slice w of the envs.
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* job_ = nullptr;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stopping_ = false;
  std::exception_ptr failure_;
};

}  // namespace fhdrl::python
