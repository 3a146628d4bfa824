#include <fhdrl/control/td3_controller.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/learning/evaluation.hpp>
#include <fhdrl/learning/td3_training_config.hpp>
#include <fhdrl/nn/mlp_io.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace fhdrl {

std::string EvalResult::to_json() const {
  nlohmann::json j;
  j["episodes"] = episodes;
  j["success_rate"] = success_rate();
  j["collision_rate"] = collision_rate();
  j["timeout_rate"] = timeout_rate();
  j["mean_time_s"] = mean_time_s;
  j["mean_return"] = mean_return;
  j["goals"] = goals;
  j["collisions"] = collisions;
  j["timeouts"] = timeouts;
  const auto [s_lo, s_hi] = wilson_interval(goals, episodes);
  const auto [c_lo, c_hi] = wilson_interval(collisions, episodes);
  j["success_ci95"] = {s_lo, s_hi};
  j["collision_ci95"] = {c_lo, c_hi};
  j["shield"] = shielded;
  if (shielded) j["shield_intervention_rate"] = actions ? static_cast<double>(shield_interventions) / actions : 0.0;
  return j.dump();
}

std::pair<double, double> wilson_interval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = trials;
  const double p = successes / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

bool shield_action(DynamicShield& shield, const NavEnv& env, float* action) {
  const Simulation& sim = env.simulation();
  shield.observe(sim.last_scan(), sim.sensor_pose(), sim.time());
  const Twist command = shield.filter(env.observation().action_to_command(action), sim.pose());
  if (!shield.intervened()) return false;
  env.observation().command_to_action(command, action);
  return true;
}

namespace {

// Counts one finished episode of outcome `outcome` into r; time_sum gathers the goal times.
void count_outcome(EpisodeOutcome outcome, const NavEnv& env, EvalResult& r, double& time_sum) {
  if (outcome == EpisodeOutcome::Goal) {
    ++r.goals;
    time_sum += env.elapsed();
  } else if (outcome == EpisodeOutcome::Collision) {
    ++r.collisions;
  } else {
    ++r.timeouts;
  }
}

}  // namespace

EvalResult evaluate_actor(Mlp& actor, NavEnv& env, int episodes, std::uint64_t seed, DynamicShield* shield) {
  require(actor.input_size() == env.obs_dim() && actor.output_size() == 2, "actor",
          "input size = observation size and 2 outputs", actor.input_size());
  EvalResult r;
  r.shielded = shield != nullptr;
  double time_sum = 0.0, return_sum = 0.0;
  float action[2];
  for (int e = 0; e < episodes; ++e) {
    const float* obs = env.reset(evaluation_episode_seed(seed, static_cast<std::uint64_t>(e)));
    if (shield) shield->reset();
    double ret = 0.0;
    for (;;) {
      actor.forward(obs, action);
      ++r.actions;
      if (shield && shield_action(*shield, env, action)) ++r.shield_interventions;
      const NavStep s = env.step(action);
      ret += s.reward;
      obs = s.obs;
      if (s.outcome == EpisodeOutcome::Running) continue;
      count_outcome(s.outcome, env, r, time_sum);
      break;
    }
    return_sum += ret;
    ++r.episodes;
  }
  r.mean_time_s = r.goals ? time_sum / r.goals : 0.0;
  r.mean_return = r.episodes ? return_sum / r.episodes : 0.0;
  return r;
}

Mlp stop_baseline_actor(int obs_dim) {
  Mlp stop({obs_dim, 2}, {Activation::tanh()});  // zero weights
  stop.layer(0).bias(0) = -20.0f;                // a0 = tanh(-20) = -1: v = 0
  return stop;
}

std::string shielded_eval_json(const EvalResult& shielded, const EvalResult& actor_only) {
  nlohmann::json j = nlohmann::json::parse(shielded.to_json());
  j["actor_only"] = nlohmann::json::parse(actor_only.to_json());
  return j.dump();
}

std::string evaluate_weights_file(Td3TrainingConfig config, const std::string& weights_path, int episodes,
                                  std::uint64_t seed, bool shield) {
  LoadedMlp loaded = load_mlp_with_metadata(weights_path);
  // Observe as the actor was trained to (its metadata), whatever the config says.
  config.env.observation = observation_config_from_metadata(loaded.metadata, weights_path);
  PolicyObservation(config.env.observation).check_metadata(loaded.metadata, weights_path);
  load_env_maps(config.env, config.map_paths);
  NavEnv env(config.env);
  const EvalResult bare = evaluate_actor(loaded.mlp, env, episodes, seed);
  if (!shield) return bare.to_json();
  // The shield's command goes back into the policy's action range (shield_action), which has no
  // reverse: here it may not back up.
  DynamicShieldConfig shield_config = Td3ControllerConfig{}.dynamic_shield;
  shield_config.max_reverse_v = 0.0;
  DynamicShield dynamic_shield(shield_config, command_limits(config.env.observation));
  const EvalResult shielded = evaluate_actor(loaded.mlp, env, episodes, seed, &dynamic_shield);
  return shielded_eval_json(shielded, bare);
}

std::string evaluate_stop_baseline(Td3TrainingConfig config, int episodes, std::uint64_t seed) {
  load_env_maps(config.env, config.map_paths);
  config.env.observation.max_reverse_v = 0.0;  // a0 = -1 is a stop
  NavEnv env(config.env);
  Mlp stop = stop_baseline_actor(env.obs_dim());
  return evaluate_actor(stop, env, episodes, seed).to_json();
}

}  // namespace fhdrl
