#include <fhdrl/core/error.hpp>
#include <fhdrl/learning/replay_buffer.hpp>

#include <algorithm>
#include <cassert>

namespace fhdrl {

ReplayBuffer::ReplayBuffer(std::size_t capacity, int obs_dim, int act_dim)
    : capacity_(capacity), obs_dim_(obs_dim), act_dim_(act_dim) {
  require(capacity > 0, "replay_buffer.capacity", "> 0", static_cast<double>(capacity));
  require(obs_dim > 0, "replay_buffer.obs_dim", "> 0", obs_dim);
  require(act_dim > 0, "replay_buffer.act_dim", "> 0", act_dim);
  const auto o = static_cast<std::size_t>(obs_dim), a = static_cast<std::size_t>(act_dim);
  obs_.assign(capacity * o, 0.0f);
  next_obs_.assign(capacity * o, 0.0f);
  action_.assign(capacity * a, 0.0f);
  reward_.assign(capacity, 0.0f);
  done_.assign(capacity, 0.0f);
}

void ReplayBuffer::add(const float* obs, const float* action, float reward, const float* next_obs, bool done) {
  const auto o = static_cast<std::size_t>(obs_dim_), a = static_cast<std::size_t>(act_dim_);
  std::copy(obs, obs + o, obs_.begin() + static_cast<std::ptrdiff_t>(next_ * o));
  std::copy(next_obs, next_obs + o, next_obs_.begin() + static_cast<std::ptrdiff_t>(next_ * o));
  std::copy(action, action + a, action_.begin() + static_cast<std::ptrdiff_t>(next_ * a));
  reward_[next_] = reward;
  done_[next_] = done ? 1.0f : 0.0f;
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

void ReplayBuffer::sample(int batch_size, Rng& rng, TransitionBatch& out) const {
  assert(size_ > 0 && batch_size > 0);
  out.obs.resize(obs_dim_, batch_size);
  out.next_obs.resize(obs_dim_, batch_size);
  out.action.resize(act_dim_, batch_size);
  out.reward.resize(batch_size);
  out.done.resize(batch_size);
  const auto o = static_cast<std::size_t>(obs_dim_), a = static_cast<std::size_t>(act_dim_);
  for (int j = 0; j < batch_size; ++j) {
    const auto i = static_cast<std::size_t>(rng.uniform_int(size_));
    // Column-major batches make each sample's column contiguous, so a sample is three memcpy's.
    std::copy_n(obs_.data() + i * o, o, out.obs.col(j).data());
    std::copy_n(next_obs_.data() + i * o, o, out.next_obs.col(j).data());
    std::copy_n(action_.data() + i * a, a, out.action.col(j).data());
    out.reward[j] = reward_[i];
    out.done[j] = done_[i];
  }
}

void ReplayBuffer::set_position(std::size_t size, std::size_t next_slot) {
  require(size <= capacity_, "replay_buffer.size", "<= capacity " + std::to_string(capacity_), static_cast<double>(size));
  require(next_slot < capacity_, "replay_buffer.next_slot", "< capacity " + std::to_string(capacity_),
          static_cast<double>(next_slot));
  size_ = size;
  next_ = next_slot;
}

}  // namespace fhdrl
