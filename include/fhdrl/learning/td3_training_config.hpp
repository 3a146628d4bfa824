#pragma once
/// What a TD3 training run of the navigation policy is: env, learner, noise and schedule, and the
/// YAML file that states it (configs/td3.yaml).
#include <fhdrl/learning/exploration_noise.hpp>
#include <fhdrl/learning/nav_env.hpp>
#include <fhdrl/learning/td3.hpp>

#include <cstdint>
#include <optional>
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

  /// Throws ParameterError naming the field and the bad value. env.maps may still be empty while
  /// map_paths names the maps (they are loaded when training starts).
  void validate() const;
};

/// Reads a YAML file over `base` and validates the result. Sections env, sim, robot, lidar,
/// obstacles, odometry, observation, reward, td3, noise, training; every key is the name of its
/// C++ field (env.maps fills map_paths; td3.obs_dim has no key: it follows the observation).
/// Unknown sections or keys, values of the wrong type and invalid values are FormatErrors naming
/// the file and the key; FileError when the file cannot be read.
Td3TrainingConfig load_td3_training_config(const std::string& yaml_path, Td3TrainingConfig base = {});

/// Every field of `config` that has a YAML key, as ("section.key", value as YAML text), in the
/// order of configs/td3.yaml. The loader reads exactly these keys.
std::vector<std::pair<std::string, std::string>> td3_training_config_fields(const Td3TrainingConfig& config);

/// The "section.key" names a YAML file sets, in file order (to check a file states every key).
/// FileError / FormatError as load_td3_training_config.
std::vector<std::string> yaml_keys_in(const std::string& yaml_path);

/// Loads the maps of `map_paths` (map_server YAMLs) into `env.maps`, replacing what it held.
void load_env_maps(NavEnvConfig& env, const std::vector<std::string>& map_paths);

}  // namespace fhdrl

namespace fhdrl {

/// Command-line overrides of a training config (fhdrl_train); a negative or zero value keeps the
/// config's own.
/// Command-line values that replace a config field when given (and are validated with it).
struct Td3TrainingOverrides {
  std::optional<std::int64_t> total_steps;   ///< training.total_steps
  std::optional<int> dynamic_obstacles;      ///< obstacles.count
  std::optional<double> lidar_noise;         ///< lidar.noise_stddev, metres
  std::optional<double> lidar_dropout;       ///< lidar.dropout, probability
};

/// The config of `yaml_path` (the compiled defaults when empty) with `overrides` applied, then
/// validated: ParameterError naming the field for a bad override (--steps 0, --lidar-noise nan),
/// FormatError naming the file for a bad file.
Td3TrainingConfig td3_training_config(const std::string& yaml_path, const Td3TrainingOverrides& overrides);

}  // namespace fhdrl
