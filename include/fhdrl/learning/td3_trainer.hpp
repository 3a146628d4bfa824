#pragma once
/// The TD3 training loop of the navigation policy on NavEnv, as `fhdrl_train` runs it: act (random
/// for start_steps, then the actor plus decaying Gaussian noise, optionally shielded), store the
/// transition, update, and every so often log, evaluate (keeping the best actor) and checkpoint.
#include <fhdrl/io/csv.hpp>
#include <fhdrl/learning/evaluation.hpp>
#include <fhdrl/learning/nav_env.hpp>
#include <fhdrl/learning/td3.hpp>
#include <fhdrl/learning/td3_training_config.hpp>
#include <fhdrl/learning/training_checkpoint.hpp>

#include <chrono>
#include <cstdint>
#include <deque>
#include <fstream>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fhdrl {

/// Where a training run writes and what it records.
struct TrainingOutputs {
  std::string out_path;      ///< final actor; beside it <stem>_best.safetensors, <stem>_episodes.csv,
                             ///< <stem>_losses.csv, <stem>_eval.csv and the checkpoint dir <stem>_checkpoint
  std::string resume_dir;    ///< a checkpoint dir to continue from, or empty
  std::string command_line;  ///< stored in the weights metadata
  /// Test hook: called as each checkpoint file is written (see CheckpointHook).
  CheckpointHook checkpoint_hook;
};

/// Metadata stored with a trained actor: observation layout, action scaling, reward, command.
std::map<std::string, std::string> training_metadata(const Td3TrainingConfig& config, const std::string& command_line,
                                                     std::int64_t steps);

class Td3Trainer {
 public:
  /// Loads the maps, validates the config, builds learner and envs, resumes from
  /// outputs.resume_dir when given and opens the CSV logs (appended to on resume, the rows past the
  /// checkpoint's step dropped). Progress lines go to `log`. Throws ParameterError for a bad
  /// config, FileError when an output cannot be written, FormatError for a bad checkpoint.
  Td3Trainer(Td3TrainingConfig config, TrainingOutputs outputs, std::ostream& log);
  ~Td3Trainer();
  Td3Trainer(const Td3Trainer&) = delete;
  Td3Trainer& operator=(const Td3Trainer&) = delete;

  /// Trains to config.total_steps; returns the final evaluation. Call once.
  EvalResult run();

  std::int64_t step() const { return state_.step; }
  const Td3& learner() const { return td3_; }

 private:
  void resume();
  void open_logs(bool append);
  void start_episode();
  void train_step();
  void choose_action();
  void store(const NavStep& s);
  void update();
  void finish_episode(const NavStep& s);
  void log_progress();
  EvalResult evaluate();
  void save_actor(const std::string& path);
  void checkpoint();

  Td3TrainingConfig config_;
  TrainingOutputs outputs_;
  std::ostream& log_;
  std::string stem_, checkpoint_dir_, best_path_;
  Rng init_rng_;
  Td3 td3_;
  TrainerState state_;
  Rng rng_;
  CsvLog episodes_csv_, losses_csv_, eval_csv_;
  NavEnv env_, eval_env_;
  std::uint64_t eval_seed_ = 0;
  std::unique_ptr<DynamicShield> shield_, eval_shield_;

  std::vector<float> obs_;
  float action_[2] = {0.0f, 0.0f};
  double episode_return_ = 0.0;
  std::deque<int> recent_;  // 1 = goal, over the last 100 episodes
  double return_sum_window_ = 0.0;
  int episodes_window_ = 0;
  Td3Losses last_losses_;
  std::chrono::steady_clock::time_point t0_, window_start_;
  std::int64_t updates_window_ = 0;
};

/// Trains, logging progress lines to `log`; returns the final evaluation (Td3Trainer::run()).
EvalResult train_td3(Td3TrainingConfig config, const TrainingOutputs& outputs, std::ostream& log);

}  // namespace fhdrl
