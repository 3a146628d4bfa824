#include "local_nav.hpp"

#include <fhdrl/core/error.hpp>

#include <algorithm>
#include <cstring>

namespace fhdrl::python {

NavStep LocalNav::step(const float* action) {
  if (ended_) throw Error("LocalNav.step: the episode has ended; call reset() first");
  const NavStep s = env_->step(action);
  ended_ = s.terminal || s.truncated;
  return s;
}

LocalNavVector::LocalNavVector(const Td3TrainingConfig& config, int n, int threads) {
  if (n < 1) throw ParameterError("num_envs", "must be >= 1, got " + std::to_string(n));
  for (int i = 0; i < n; ++i) envs_.push_back(std::make_unique<LocalNav>(config));
  obs_dim_ = envs_.front()->obs_dim();
  needs_reset_.assign(n, 1);
  obs_.assign(static_cast<std::size_t>(n) * obs_dim_, 0.0f);
  rewards_.assign(n, 0.0);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  outcomes_.assign(n, "running");
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, n);
  for (int w = 0; w + 1 < threads; ++w) workers_.emplace_back([this, w] { worker_loop(w); });
}

LocalNavVector::~LocalNavVector() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (auto& t : workers_) t.join();
}

void LocalNavVector::worker_loop(int worker) {
  std::uint64_t seen = 0;
  for (;;) {
    const std::function<void(int)>* job = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      job = job_;
    }
    std::exception_ptr error;
    try {
      (*job)(worker);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (error && !failure_) failure_ = error;
    if (--pending_ == 0) done_.notify_one();
  }
}

// Runs work(slice) for every slice: the workers take slices 0..w-1, the caller the last one.
void LocalNavVector::run_parallel(const std::function<void(int)>& work) {
  const int slices = threads();
  if (slices == 1) {
    work(0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &work;
    pending_ = slices - 1;
    failure_ = nullptr;
    ++generation_;
  }
  start_.notify_all();
  std::exception_ptr mine;
  try {
    work(slices - 1);
  } catch (...) {
    mine = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
  if (mine) std::rethrow_exception(mine);
  if (failure_) std::rethrow_exception(failure_);
}

void LocalNavVector::reset(const std::vector<std::uint64_t>& seeds) {
  if (seeds.size() != envs_.size())
    throw ParameterError("seed", "needs one seed per env (" + std::to_string(envs_.size()) + "), got " +
                                     std::to_string(seeds.size()));
  const int n = size(), slices = threads();
  run_parallel([&](int slice) {
    for (int i = slice; i < n; i += slices) {
      const float* o = envs_[i]->reset_stream(seeds[i]);
      std::memcpy(&obs_[static_cast<std::size_t>(i) * obs_dim_], o, sizeof(float) * obs_dim_);
      needs_reset_[i] = 0;
    }
  });
}

void LocalNavVector::step_one(int i, const float* action) {
  const float* o = nullptr;
  if (needs_reset_[i]) {
    o = envs_[i]->reset_next();
    rewards_[i] = 0.0;
    terminated_[i] = truncated_[i] = 0;
    outcomes_[i] = "running";
    needs_reset_[i] = 0;
  } else {
    const NavStep s = envs_[i]->step(action);
    o = s.obs;
    rewards_[i] = s.reward;
    terminated_[i] = s.terminal;
    truncated_[i] = s.truncated;
    outcomes_[i] = outcome_name(s.outcome);
    needs_reset_[i] = s.terminal || s.truncated;
  }
  std::memcpy(&obs_[static_cast<std::size_t>(i) * obs_dim_], o, sizeof(float) * obs_dim_);
}

void LocalNavVector::step(const float* actions) {
  const int n = size(), slices = threads();
  run_parallel([&](int slice) {
    for (int i = slice; i < n; i += slices) step_one(i, actions + 2 * i);
  });
}

}  // namespace fhdrl::python
