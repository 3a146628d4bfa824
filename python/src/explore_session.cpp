#include "explore_session.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/controller_factory.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>
#include <fhdrl/scoring/information_gain.hpp>

#include <algorithm>
#include <numeric>

namespace fhdrl::python {

namespace {

// Thrown inside the trial's thread to unwind it when the session is destroyed mid-trial.
struct Aborted {};

// The trial's selector: ranks the reachable candidates by path distance, describes the K nearest
// and asks the session which one to take.
class DecisionSelector : public FrontierSelector {
 public:
  DecisionSelector(ExploreSession& session, const ExplorationConfig& config, int k)
      : session_(session),
        k_(k),
        scores_(make_selector("fh", config.heuristic)),
        gain_(InformationGainConfig{config.heuristic.gain_range_m, config.heuristic.gain_rays}) {}

  std::string name() const override { return "python"; }

  Selection select(const std::vector<Frontier>& frontiers, const SelectionContext& context) const override {
    Selection out;
    out.scores.resize(frontiers.size());
    std::vector<std::size_t> ranked;
    for (std::size_t i = 0; i < frontiers.size(); ++i) {
      out.scores[i].reachable = frontiers[i].reachable();
      out.scores[i].h = 0.0;
      if (frontiers[i].reachable()) ranked.push_back(i);
    }
    if (ranked.empty()) return out;
    std::stable_sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) {
      return frontiers[a].path_distance_m < frontiers[b].path_distance_m;
    });
    if (ranked.size() > static_cast<std::size_t>(k_)) ranked.resize(static_cast<std::size_t>(k_));
    const int k = std::clamp(session_.await_choice(features(frontiers, ranked, context)), 0,
                             static_cast<int>(ranked.size()) - 1);
    out.chosen = ranked[static_cast<std::size_t>(k)];
    out.scores[*out.chosen].h = -1.0;  // below every other: the loop's hysteresis sees a clear winner
    return out;
  }

 private:
  std::vector<float> features(const std::vector<Frontier>& frontiers, const std::vector<std::size_t>& ranked,
                              const SelectionContext& context) const {
    std::vector<Frontier> chosen;
    for (std::size_t i : ranked) chosen.push_back(frontiers[i]);
    const Selection fh = scores_->select(chosen, context);
    gain_.refresh(context.costmap);
    std::vector<float> out(static_cast<std::size_t>(k_) * kExploreFeatures, 0.0f);
    for (std::size_t r = 0; r < chosen.size(); ++r) {
      float* row = &out[r * kExploreFeatures];
      row[0] = 1.0f;
      row[1] = static_cast<float>(chosen[r].path_distance_m);
      row[2] = static_cast<float>(gain_.cached(context.costmap, *chosen[r].goal_cell));
      row[3] = static_cast<float>(fh.scores[r].D.value_or(0.0));
      row[4] = static_cast<float>(fh.scores[r].O.value_or(0.0));
      row[5] = static_cast<float>(chosen[r].length_m);
    }
    return out;
  }

  ExploreSession& session_;
  int k_;
  std::unique_ptr<FrontierSelector> scores_;
  mutable InformationGain gain_;
};

}  // namespace

ExploreSession::ExploreSession(const OccupancyGrid& truth, const ExplorationConfig& config, std::uint64_t seed,
                               const std::string& controller, const std::string& weights, int candidates)
    : k_(candidates), features_(static_cast<std::size_t>(std::max(candidates, 0)) * kExploreFeatures, 0.0f) {
  if (candidates < 1) throw ParameterError("candidates", "must be >= 1, got " + std::to_string(candidates));
  const Pose2 start = default_start_pose(truth, config, seed);
  trial_ = std::make_unique<ExplorationTrial>(truth, config, start, seed, make_controller(controller, config, weights),
                                              std::make_unique<DecisionSelector>(*this, config, candidates));
  std::unique_lock<std::mutex> lock(mutex_);
  trial_turn_ = true;
  thread_ = std::thread([this] { run_trial(); });
  try {
    wait_for_pause(lock);
  } catch (...) {
    // A constructor that throws runs no destructor: the finished thread must be joined here.
    lock.unlock();
    thread_.join();
    throw;
  }
}

ExploreSession::~ExploreSession() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    aborting_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ExploreSession::run_trial() {
  std::exception_ptr failure;
  try {
    trial_->run();
  } catch (const Aborted&) {
  } catch (...) {
    failure = std::current_exception();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  failure_ = failure;
  finished_ = true;
  trial_turn_ = false;
  changed_.notify_all();
}

void ExploreSession::wait_for_pause(std::unique_lock<std::mutex>& lock) {
  changed_.wait(lock, [this] { return !trial_turn_; });
  if (failure_) {
    std::exception_ptr failure = failure_;
    failure_ = nullptr;
    std::rethrow_exception(failure);
  }
}

int ExploreSession::await_choice(std::vector<float> features) {
  std::unique_lock<std::mutex> lock(mutex_);
  features_ = std::move(features);
  trial_turn_ = false;
  changed_.notify_all();
  changed_.wait(lock, [this] { return trial_turn_ || aborting_; });
  if (aborting_) throw Aborted{};
  return choice_;
}

void ExploreSession::choose(int k) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (finished_) throw Error("Explore: the trial has finished; reset() first");
  choice_ = k;
  trial_turn_ = true;
  changed_.notify_all();
  wait_for_pause(lock);
  if (finished_) std::fill(features_.begin(), features_.end(), 0.0f);
}

double ExploreSession::explored_m2() const {
  return trial_->exploration_rate() / 100.0 * trial_->result().explorable_area_m2;
}

}  // namespace fhdrl::python
