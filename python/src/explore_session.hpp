#pragma once
// The core of fhdrl/Explore-v0: an exploration trial whose every frontier selection is a decision
// taken from Python. The trial runs on its own thread and blocks inside the selector until the
// decision arrives, so each decision sees exactly the candidates (reachable, not blacklisted) that
// the loop selects among, and the loop's own rules (hysteresis, blacklisting, termination) apply.
#include <fhdrl/exploration/exploration_config.hpp>
#include <fhdrl/exploration/trial.hpp>

#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace fhdrl::python {

/// Per-candidate features of a decision, in this order.
inline constexpr int kExploreFeatures = 6;  // valid, path_distance_m, gain_m2, D, O, length_m

class ExploreSession {
 public:
  /// Builds the trial (errors surface here) and runs it to its first decision or its end.
  /// `candidates`: K, the number of nearest candidates (by path distance) a decision chooses among.
  ExploreSession(const OccupancyGrid& truth, const ExplorationConfig& config, std::uint64_t seed,
                 const std::string& controller, const std::string& weights, int candidates);
  ~ExploreSession();
  ExploreSession(const ExploreSession&) = delete;
  ExploreSession& operator=(const ExploreSession&) = delete;

  /// Chooses candidate `k` (0 = nearest; beyond the valid ones: the last valid one) for the pending
  /// decision and runs to the next decision or the end. Error when the trial has finished.
  void choose(int k);
  /// Whether the trial has ended (no decision is pending).
  bool finished() const { return finished_; }
  /// K x kExploreFeatures floats of the pending decision, row-major; rows past the valid candidates are 0.
  const std::vector<float>& features() const { return features_; }
  int candidates() const { return k_; }
  /// The trial; read it only between calls (its thread is blocked or done then).
  const ExplorationTrial& trial() const { return *trial_; }
  /// Square metres of the explorable area known now.
  double explored_m2() const;

  /// Called by the trial's selector on the trial's thread: publishes the decision and waits.
  int await_choice(std::vector<float> features);

 private:
  void run_trial();
  void wait_for_pause(std::unique_lock<std::mutex>& lock);

  int k_;
  std::unique_ptr<ExplorationTrial> trial_;
  std::vector<float> features_;
  bool finished_ = false;

  std::mutex mutex_;
  std::condition_variable changed_;
  bool trial_turn_ = false;   // the trial's thread may run
  bool aborting_ = false;
  int choice_ = 0;
  std::exception_ptr failure_;
  std::thread thread_;
};

}  // namespace fhdrl::python
