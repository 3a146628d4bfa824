#pragma once
/// TD3 (Fujimoto et al. 2018): twin critics, clipped double-Q targets, target policy smoothing,
/// delayed actor updates and Polyak-averaged target networks. Environment-agnostic: it learns
/// from transitions added to its replay buffer; actions are in [-1, 1] (tanh), the caller scales.
#include <fhdrl/core/rng.hpp>
#include <fhdrl/learning/replay_buffer.hpp>
#include <fhdrl/nn/adam.hpp>
#include <fhdrl/nn/mlp.hpp>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace fhdrl {

/// Hyperparameters. Defaults follow the FH-DRL paper's table where a 2-core CPU allows it:
///  - obs 364 = 360 beams / 3.5 m + goal distance + goal angle / pi + previous (v, omega); act 2.
///  - actor 6 hidden layers, critic 3 (paper), all 256 wide (the paper gives no widths). One update
///    at batch 128 costs ~9 ms of one CPU core on the AVX-512 training kernel, ~30 ms on the
///    portable one (BM_Td3Update/128, docs/design/performance.md), so wider nets stay expensive.
///  - batch 256 instead of 512: half the update cost; TD3's reference code uses 256.
///  - replay capacity 2e5 instead of 1e6: 1e6 transitions of 364-float (s, s') take ~2.9 GB; 2e5 ~0.6 GB.
///  - learning rates 3e-4 (actor) / 1e-3 (critic) instead of 0.002: Adam at 0.002 on a 6-layer tanh
///    actor makes the policy saturate at +-1 early; these are TD3's published values.
///  - discount 0.99, tau 0.003, policy noise 0.2, noise clip 0.5, policy delay 2 as in the paper.
struct Td3Config {
  int obs_dim = 364;
  int act_dim = 2;
  std::vector<int> actor_hidden = {256, 256, 256, 256, 256, 256};
  std::vector<int> critic_hidden = {256, 256, 256};
  float actor_lr = 3e-4f;
  float critic_lr = 1e-3f;
  float gamma = 0.99f;
  float tau = 0.003f;
  float policy_noise = 0.2f;  ///< std-dev of target policy smoothing noise (action units)
  float noise_clip = 0.5f;    ///< smoothing noise is clipped to [-noise_clip, noise_clip]
  int policy_delay = 2;       ///< critic updates per actor (and target) update
  int batch_size = 256;
  std::size_t buffer_capacity = 200000;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// Losses of one update(); a loss is NaN when that part did not run.
struct Td3Losses {
  float critic_loss = std::numeric_limits<float>::quiet_NaN();  ///< MSE(Q1) + MSE(Q2)
  float actor_loss = std::numeric_limits<float>::quiet_NaN();   ///< -mean Q1(s, pi(s))
  bool critic_updated = false;  ///< false while the buffer holds fewer than batch_size transitions
  bool actor_updated = false;
};

class Td3 {
 public:
  /// Builds all six networks (targets start as copies) with weights drawn from init_rng.
  Td3(const Td3Config& config, Rng& init_rng);

  /// The validated hyperparameters.
  const Td3Config& config() const { return config_; }

  /// Deterministic policy: obs_dim observation values in, act_dim actions in [-1, 1] out. No allocation.
  void act(const float* obs, float* action);

  /// Stores a transition in the replay buffer (see ReplayBuffer::add).
  void add_transition(const float* obs, const float* action, float reward, const float* next_obs, bool done);

  /// One TD3 iteration: sample a batch (rng), one step on both critics, and every policy_delay-th
  /// call one actor step plus Polyak updates of the three targets. Does nothing while the buffer
  /// holds fewer than batch_size transitions. Allocates nothing after the first call.
  Td3Losses update(Rng& rng);

  /// Clipped double-Q target y = r + gamma (1 - done) min(Q1'(s', a'), Q2'(s', a')) with
  /// a' = clip(pi'(s') + clip(N(0, policy_noise), +-noise_clip), -1, 1); y is 1 x batch.
  void compute_critic_target(const TransitionBatch& batch, Rng& rng, Eigen::RowVectorXf& y);

  /// Writes networks, targets, Adam moments, counters and the replay buffer into dir (created if
  /// missing): *.safetensors plus td3_checkpoint.json, written last. `after_file`, when set, is
  /// called with each file's path once it is written (a test hook: fault injection). In place:
  /// save_training_checkpoint() (training_checkpoint.hpp) makes a checkpoint replace atomically.
  /// Throws FileError on I/O failure.
  void save_checkpoint(const std::string& dir,
                       const std::function<void(const std::string& path)>& after_file = nullptr) const;
  /// Restores everything save_checkpoint wrote, so training continues bit-identically (given the
  /// caller's Rng state). Throws FormatError when the checkpoint's architecture or buffer
  /// capacity differs from this object's config, or a file is missing or malformed.
  void load_checkpoint(const std::string& dir);

  /// The networks (obs -> action in [-1, 1]; obs + action -> Q), editable for tests and export.
  Mlp& actor() { return actor_; }
  Mlp& actor_target() { return actor_target_; }
  Mlp& critic1() { return critic1_; }
  Mlp& critic2() { return critic2_; }
  Mlp& critic1_target() { return critic1_target_; }
  Mlp& critic2_target() { return critic2_target_; }
  const Mlp& actor() const { return actor_; }
  /// The replay buffer update() samples from.
  ReplayBuffer& buffer() { return buffer_; }
  const ReplayBuffer& buffer() const { return buffer_; }
  /// Critic updates (update() calls that trained) and actor updates so far.
  std::int64_t critic_updates() const { return critic_updates_; }
  std::int64_t actor_updates() const { return actor_updates_; }

 private:
  float train_critic(Mlp& critic, Adam& optimizer);

  Td3Config config_;
  Mlp actor_, actor_target_, critic1_, critic2_, critic1_target_, critic2_target_;
  Adam actor_opt_, critic1_opt_, critic2_opt_;
  ReplayBuffer buffer_;
  std::int64_t critic_updates_ = 0;
  std::int64_t actor_updates_ = 0;

  // Reused per update so training does not allocate.
  TransitionBatch batch_;
  Eigen::RowVectorXf target_;
  Eigen::MatrixXf next_action_;
  Eigen::MatrixXf critic_input_;
  Eigen::RowVectorXf q_min_;
  Eigen::MatrixXf grad_q_;
  Eigen::MatrixXf grad_critic_input_;
};

}  // namespace fhdrl
