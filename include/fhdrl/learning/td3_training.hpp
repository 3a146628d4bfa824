#pragma once
/// TD3 training and evaluation of the navigation policy on NavEnv, as `fhdrl_train` runs them.
#include <fhdrl/control/dynamic_shield.hpp>
#include <fhdrl/exploration/nav_env.hpp>
#include <fhdrl/nn/exploration_noise.hpp>
#include <fhdrl/nn/td3.hpp>

#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace fhdrl {

struct Td3TrainingConfig {
  NavEnvConfig env;
  /// obs_dim is overwritten with env.observation.obs_dim() and act_dim must be 2.
  Td3Config td3;
  ExplorationNoise noise;
  std::vector<std::string> map_paths;  ///< map_server YAMLs loaded into env.maps
  std::int64_t total_steps = 200000;   ///< environment steps (one per 0.2 s action)
  std::int64_t start_steps = 5000;     ///< uniform random actions before the policy acts
  int updates_per_step = 1;            ///< TD3 updates per environment step
  /// Curriculum: training goals at most curriculum_goal_max metres away at step 0, growing
  /// linearly to env.goal_max at curriculum_steps (0 disables). Evaluation always uses env.goal_max.
  double curriculum_goal_max = 2.5;
  std::int64_t curriculum_steps = 0;
  std::int64_t eval_every = 25000;     ///< steps between evaluations (0: only at the end)
  int eval_episodes = 30;
  /// Dynamic obstacles in the in-training evaluations (-1: env's own count). Training may use more
  /// than the evaluation to meet moving obstacles more often; checkpoints are then still picked on
  /// the evaluation's count.
  int eval_dynamic_obstacles = -1;
  /// Shielded training: every action, random or the policy's, passes the dynamic-obstacle shield
  /// (DynamicShieldConfig defaults, as the TD3 controller runs it) before the environment, and the
  /// replay buffer stores the action that was executed; the in-training evaluations are shielded
  /// too, so checkpoints are picked as they will be deployed.
  bool shield = false;
  std::int64_t checkpoint_every = 25000;  ///< steps between checkpoints (0: none)
  std::int64_t log_every = 2000;          ///< steps between progress lines
  std::uint64_t seed = 1;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// Reads a YAML file over `base`: sections env, obstacles, observation, reward, td3, noise,
/// training. Unknown sections or keys are FormatErrors naming the file and the key.
Td3TrainingConfig load_td3_training_config(const std::string& yaml_path, Td3TrainingConfig base = {});

/// Outcome counts of an evaluation (episodes never seen in training: evaluation_episode_seed).
struct EvalResult {
  int episodes = 0;
  int goals = 0;
  int collisions = 0;
  int timeouts = 0;
  double mean_time_s = 0.0;      ///< mean sim time of the successful episodes, seconds
  double mean_return = 0.0;
  bool shielded = false;         ///< whether a DynamicShield filtered the actor's commands
  std::int64_t actions = 0;      ///< actions taken over all episodes
  std::int64_t shield_interventions = 0;  ///< actions the shield replaced
  double success_rate() const { return episodes ? static_cast<double>(goals) / episodes : 0.0; }
  double collision_rate() const { return episodes ? static_cast<double>(collisions) / episodes : 0.0; }
  double timeout_rate() const { return episodes ? static_cast<double>(timeouts) / episodes : 0.0; }
  /// One JSON object on one line: episodes, success_rate, collision_rate, timeout_rate, mean_time_s,
  /// the counts, 95 % Wilson intervals success_ci95 / collision_ci95 ([lo, hi]), "shield" (bool)
  /// and, when shielded, shield_intervention_rate (replaced actions / actions).
  std::string to_json() const;
};

/// Wilson score interval of a binomial proportion (successes of trials) at z standard deviations
/// (1.96: 95 %); {0, 1} for no trials.
std::pair<double, double> wilson_interval(int successes, int trials, double z = 1.96);

/// Runs the deterministic actor (obs -> 2 actions in [-1, 1]) for `episodes` episodes seeded by
/// evaluation_episode_seed(seed, i). With a shield, every action passes through it as in the TD3
/// controller (the shield observes each scan at the robot's pose and may replace the command).
EvalResult evaluate_actor(Mlp& actor, NavEnv& env, int episodes, std::uint64_t seed, DynamicShield* shield = nullptr);

/// Where a training run writes and what it records.
struct TrainingOutputs {
  std::string out_path;      ///< final actor; beside it <stem>_best.safetensors, <stem>_episodes.csv,
                             ///< <stem>_losses.csv, <stem>_eval.csv and the checkpoint dir <stem>_checkpoint
  std::string resume_dir;    ///< a checkpoint dir to continue from, or empty
  std::string command_line;  ///< stored in the weights metadata
};

/// Metadata stored with a trained actor: observation layout, action scaling, reward, command.
std::map<std::string, std::string> training_metadata(const Td3TrainingConfig& config, const std::string& command_line,
                                                     std::int64_t steps);

/// Trains, logging progress lines to `log`; returns the final evaluation. Throws FileError when
/// an output cannot be written, FormatError for a bad resume checkpoint.
EvalResult train_td3(Td3TrainingConfig config, const TrainingOutputs& outputs, std::ostream& log);

}  // namespace fhdrl
