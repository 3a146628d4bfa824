#pragma once
/// A fixed-capacity ring of transitions (s, a, r, s', done) in contiguous preallocated float arrays.
#include <fhdrl/core/rng.hpp>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace fhdrl {

/// A sampled minibatch, one transition per column (features x batch, column-major).
struct TransitionBatch {
  Eigen::MatrixXf obs;       ///< obs_dim x batch
  Eigen::MatrixXf action;    ///< act_dim x batch, in [-1, 1]
  Eigen::RowVectorXf reward;
  Eigen::MatrixXf next_obs;  ///< obs_dim x batch
  Eigen::RowVectorXf done;   ///< 1 where the episode terminated (no bootstrap), else 0
};

class ReplayBuffer {
 public:
  /// Allocates capacity transitions up front; throws ParameterError for non-positive sizes.
  ReplayBuffer(std::size_t capacity, int obs_dim, int act_dim);

  /// Stores one transition, overwriting the oldest once full. obs / next_obs have obs_dim values,
  /// action act_dim. done means a true terminal state (not a timeout). Does not allocate.
  void add(const float* obs, const float* action, float reward, const float* next_obs, bool done);

  /// Fills out with batch_size transitions drawn uniformly with replacement using rng.
  /// Requires size() > 0. Allocates only when out's batch size changes.
  void sample(int batch_size, Rng& rng, TransitionBatch& out) const;

  /// Transitions stored, at most capacity().
  std::size_t size() const { return size_; }
  /// Fixed number of slots.
  std::size_t capacity() const { return capacity_; }
  /// Floats per observation.
  int obs_dim() const { return obs_dim_; }
  /// Floats per action.
  int act_dim() const { return act_dim_; }
  /// Slot the next add() writes.
  std::size_t next_slot() const { return next_; }

  /// Raw storage, slot-major (slot i's observation is obs_data()[i*obs_dim .. +obs_dim)); for checkpoints.
  std::vector<float>& obs_data() { return obs_; }
  std::vector<float>& action_data() { return action_; }
  std::vector<float>& reward_data() { return reward_; }
  std::vector<float>& next_obs_data() { return next_obs_; }
  std::vector<float>& done_data() { return done_; }
  const std::vector<float>& obs_data() const { return obs_; }
  const std::vector<float>& action_data() const { return action_; }
  const std::vector<float>& reward_data() const { return reward_; }
  const std::vector<float>& next_obs_data() const { return next_obs_; }
  const std::vector<float>& done_data() const { return done_; }
  /// Restores the ring position after the raw arrays were filled (checkpoint load).
  void set_position(std::size_t size, std::size_t next_slot);

 private:
  std::size_t capacity_;
  int obs_dim_;
  int act_dim_;
  std::size_t size_ = 0;
  std::size_t next_ = 0;
  std::vector<float> obs_, action_, reward_, next_obs_, done_;
};

}  // namespace fhdrl
