#pragma once
/// Evaluation of a navigation actor on NavEnv: outcome counts with Wilson intervals, bare or behind
/// the dynamic-obstacle shield, and the fixed baselines `fhdrl_train --eval-baseline` runs.
#include <fhdrl/control/dynamic_shield.hpp>
#include <fhdrl/learning/nav_env.hpp>
#include <fhdrl/nn/mlp.hpp>

#include <cstdint>
#include <string>
#include <utility>

namespace fhdrl {

struct Td3TrainingConfig;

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

/// Passes `action` (2 values in [-1, 1]) through the shield as the TD3 controller does: the shield
/// sees the env's last scan from the robot's pose and may replace the command. Returns whether it did.
bool shield_action(DynamicShield& shield, const NavEnv& env, float* action);

/// Runs the deterministic actor (obs -> 2 actions in [-1, 1]) for `episodes` episodes seeded by
/// evaluation_episode_seed(seed, i). With a shield, every action passes through it as in the TD3
/// controller (the shield observes each scan at the robot's pose and may replace the command).
EvalResult evaluate_actor(Mlp& actor, NavEnv& env, int episodes, std::uint64_t seed, DynamicShield* shield = nullptr);

/// The "stop" baseline actor: zero weights and a0 = tanh(-20) = -1, i.e. v = 0 when the observation
/// has max_reverse_v = 0: a robot that stands still for the whole episode.
Mlp stop_baseline_actor(int obs_dim);

/// The evaluation JSON of fhdrl_train --eval: the shielded result's object with "actor_only" holding
/// the bare actor's object.
std::string shielded_eval_json(const EvalResult& shielded, const EvalResult& actor_only);

/// fhdrl_train --eval: the actor of a weights file, observed as its metadata says (whatever the
/// config's observation), on `config`'s env (maps loaded from map_paths). With `shield`, the JSON of
/// shielded_eval_json() (td3_controller's shield defaults); without, the bare actor's. FileError /
/// FormatError for a bad weights file.
std::string evaluate_weights_file(Td3TrainingConfig config, const std::string& weights_path, int episodes,
                                  std::uint64_t seed, bool shield);

/// fhdrl_train --eval-baseline stop: the stop_baseline_actor() on `config`'s env, JSON of its result.
std::string evaluate_stop_baseline(Td3TrainingConfig config, int episodes, std::uint64_t seed);

}  // namespace fhdrl
