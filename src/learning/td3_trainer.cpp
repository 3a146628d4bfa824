#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/td3_training.hpp>
#include <fhdrl/io/csv.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/nn/mlp_io.hpp>

#include "exploration/yaml_sections.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>

namespace fhdrl {

void Td3TrainingConfig::validate() const {
  env.validate();
  Td3Config t = td3;
  t.obs_dim = env.observation.obs_dim();
  t.validate();
  require(td3.act_dim == 2, "td3.act_dim", "2 (v, omega)", td3.act_dim);
  noise.validate();
  require(total_steps > 0, "training.total_steps", "> 0", static_cast<double>(total_steps));
  require(start_steps >= 0, "training.start_steps", ">= 0", static_cast<double>(start_steps));
  require(updates_per_step >= 0, "training.updates_per_step", ">= 0", updates_per_step);
  require(curriculum_steps >= 0, "training.curriculum_steps", ">= 0", static_cast<double>(curriculum_steps));
  require(std::isfinite(curriculum_goal_max) && curriculum_goal_max > 0.0, "training.curriculum_goal_max",
          "> 0 metres", curriculum_goal_max);
  require(eval_every >= 0, "training.eval_every", ">= 0", static_cast<double>(eval_every));
  require(eval_episodes >= 1, "training.eval_episodes", ">= 1", eval_episodes);
  require(eval_dynamic_obstacles >= -1, "training.eval_dynamic_obstacles", ">= -1 (-1: env's count)",
          eval_dynamic_obstacles);
  require(checkpoint_every >= 0, "training.checkpoint_every", ">= 0", static_cast<double>(checkpoint_every));
  require(log_every >= 1, "training.log_every", ">= 1", static_cast<double>(log_every));
}

namespace {

using yaml_sections::Section;
using yaml_sections::set;

std::string stem_of(const std::string& out_path) {
  std::filesystem::path p(out_path);
  return (p.parent_path() / p.stem()).string();
}

}  // namespace

Td3TrainingConfig load_td3_training_config(const std::string& yaml_path, Td3TrainingConfig c) {
  const YAML::Node root = yaml_sections::load_file(yaml_path, "TD3 training config");
  std::string reward_kind = reward_kind_name(c.env.reward.kind);
  const std::map<std::string, Section> sections = {
      {"env",
       {{"arena_size", set(c.env.arena_size)},
        {"resolution", set(c.env.resolution)},
        {"min_boxes", set(c.env.min_boxes)},
        {"max_boxes", set(c.env.max_boxes)},
        {"box_min", set(c.env.box_min)},
        {"box_max", set(c.env.box_max)},
        {"max_walls", set(c.env.max_walls)},
        {"wall_min", set(c.env.wall_min)},
        {"wall_max", set(c.env.wall_max)},
        {"map_probability", set(c.env.map_probability)},
        {"maps", set(c.map_paths)},
        {"goal_min", set(c.env.goal_min)},
        {"goal_max", set(c.env.goal_max)},
        {"goal_tolerance", set(c.env.goal_tolerance)},
        {"collision_range", set(c.env.collision_range)},
        {"start_clearance", set(c.env.start_clearance)},
        {"action_period", set(c.env.action_period)},
        {"episode_time", set(c.env.episode_time)}}},
      {"obstacles",
       {{"count", set(c.env.sim.obstacles.count)},
        {"size", set(c.env.sim.obstacles.size)},
        {"speed", set(c.env.sim.obstacles.speed)},
        {"min_start_distance", set(c.env.sim.obstacles.min_start_distance)}}},
      {"observation",
       {{"sectors", set(c.env.observation.sectors)},
        {"range_max", set(c.env.observation.range_max)},
        {"goal_distance_max", set(c.env.observation.goal_distance_max)},
        {"max_reverse_v", set(c.env.observation.max_reverse_v)},
        {"closing_rate", set(c.env.observation.closing_rate)},
        {"closing_scale", set(c.env.observation.closing_scale)}}},
      {"reward",
       {{"kind", set(reward_kind)},
        {"paper_scale", set(c.env.reward.paper_scale)},
        {"progress_gain", set(c.env.reward.progress_gain)},
        {"turn_cost", set(c.env.reward.turn_cost)},
        {"time_cost", set(c.env.reward.time_cost)},
        {"proximity_range", set(c.env.reward.proximity_range)},
        {"proximity_cost", set(c.env.reward.proximity_cost)},
        {"approach_cost", set(c.env.reward.approach_cost)},
        {"approach_range", set(c.env.reward.approach_range)},
        {"approach_speed", set(c.env.reward.approach_speed)},
        {"goal_reward", set(c.env.reward.goal_reward)},
        {"collision_penalty", set(c.env.reward.collision_penalty)},
        {"drl_goal_reward", set(c.env.reward.drl_goal_reward)},
        {"drl_collision_penalty", set(c.env.reward.drl_collision_penalty)}}},
      {"td3",
       {{"actor_hidden", set(c.td3.actor_hidden)},
        {"critic_hidden", set(c.td3.critic_hidden)},
        {"actor_lr", set(c.td3.actor_lr)},
        {"critic_lr", set(c.td3.critic_lr)},
        {"gamma", set(c.td3.gamma)},
        {"tau", set(c.td3.tau)},
        {"policy_noise", set(c.td3.policy_noise)},
        {"noise_clip", set(c.td3.noise_clip)},
        {"policy_delay", set(c.td3.policy_delay)},
        {"batch_size", set(c.td3.batch_size)},
        {"buffer_capacity", set(c.td3.buffer_capacity)}}},
      {"noise",
       {{"sigma_start", set(c.noise.sigma_start)},
        {"sigma_min", set(c.noise.sigma_min)},
        {"decay_steps", set(c.noise.decay_steps)}}},
      {"training",
       {{"total_steps", set(c.total_steps)},
        {"start_steps", set(c.start_steps)},
        {"updates_per_step", set(c.updates_per_step)},
        {"curriculum_goal_max", set(c.curriculum_goal_max)},
        {"curriculum_steps", set(c.curriculum_steps)},
        {"eval_every", set(c.eval_every)},
        {"eval_episodes", set(c.eval_episodes)},
        {"eval_dynamic_obstacles", set(c.eval_dynamic_obstacles)},
        {"shield", set(c.shield)},
        {"checkpoint_every", set(c.checkpoint_every)},
        {"log_every", set(c.log_every)},
        {"seed", set(c.seed)}}},
  };
  yaml_sections::apply(root, sections, yaml_path);
  try {
    c.env.reward.kind = parse_reward_kind(reward_kind, "reward.kind");
  } catch (const ParameterError& e) {
    throw FormatError(yaml_path, e.what());
  }
  return c;
}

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

namespace {

// Passes `action` through the shield as the TD3 controller does: the shield sees the environment's
// last scan from the robot's pose and may replace the command. Returns whether it did.
bool shield_action(DynamicShield& shield, const NavEnv& env, float* action) {
  const Simulation& sim = env.simulation();
  shield.observe(sim.last_scan(), sim.sensor_pose(), sim.time());
  const Twist command = shield.filter(env.observation().action_to_command(action), sim.pose());
  if (!shield.intervened()) return false;
  env.observation().command_to_action(command, action);
  return true;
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
      if (s.outcome == EpisodeOutcome::Goal) {
        ++r.goals;
        time_sum += env.elapsed();
      } else if (s.outcome == EpisodeOutcome::Collision) {
        ++r.collisions;
      } else {
        ++r.timeouts;
      }
      break;
    }
    return_sum += ret;
    ++r.episodes;
  }
  r.mean_time_s = r.goals ? time_sum / r.goals : 0.0;
  r.mean_return = r.episodes ? return_sum / r.episodes : 0.0;
  return r;
}

std::map<std::string, std::string> training_metadata(const Td3TrainingConfig& c, const std::string& command_line,
                                                     std::int64_t steps) {
  PolicyObservation observation(c.env.observation);
  auto m = observation.metadata(c.env.sim.lidar.beams);
  const RewardConfig& r = c.env.reward;
  std::ostringstream reward;
  switch (r.kind) {
    case RewardKind::Paper:
      reward << "paper Algorithm 2 x " << r.paper_scale << " (goal +5000, collision -2000, -50 below 1.5 T_c, T_c "
             << c.env.collision_range << " m)";
      break;
    case RewardKind::Progress:
      reward << "progress: " << r.progress_gain << "*(d_prev-d) - " << r.turn_cost << "*|omega|/max_omega - "
             << r.time_cost << " - " << r.proximity_cost << "*max(0," << r.proximity_range << "-min_range)/"
             << r.proximity_range;
      if (r.approach_cost > 0.0)
        reward << " - " << r.approach_cost << "*max_sector(clamp(closing/" << r.approach_speed << ",0,1)*max(0,1-range/"
               << r.approach_range << "))";
      reward << "; goal " << r.goal_reward << ", collision " << r.collision_penalty;
      break;
    case RewardKind::DrlNav:
      reward << "drl_nav: v/max_v/2 - |omega|/max_omega/2 - max(0,1-min_range)/2; goal " << r.drl_goal_reward
             << ", collision " << r.drl_collision_penalty;
      break;
  }
  m["fhdrl.reward"] = reward.str();
  m["fhdrl.env"] = "arena " + std::to_string(c.env.arena_size) + " m, dynamic obstacles " +
                   std::to_string(c.env.sim.obstacles.count) + ", goal " + std::to_string(c.env.goal_min) + ".." +
                   std::to_string(c.env.goal_max) + " m, tolerance " + std::to_string(c.env.goal_tolerance) +
                   " m, action period " + std::to_string(c.env.action_period) + " s";
  m["fhdrl.train.command"] = command_line;
  m["fhdrl.train.seed"] = std::to_string(c.seed);
  m["fhdrl.train.steps"] = std::to_string(steps);
  if (c.shield) m["fhdrl.train.shield"] = "dynamic obstacle shield (defaults) on every executed action";
  return m;
}

namespace {

std::ofstream open_csv(const std::string& path, bool append, const std::vector<std::string>& header) {
  const bool exists = std::filesystem::exists(path);
  std::ofstream f(path, append ? std::ios::app : std::ios::trunc);
  if (!f) throw FileError(path, "cannot write the training log");
  if (!append || !exists) f << csv_row(header);
  return f;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

EvalResult train_td3(Td3TrainingConfig config, const TrainingOutputs& outputs, std::ostream& log) {
  config.td3.obs_dim = config.env.observation.obs_dim();
  config.env.maps.clear();
  for (const auto& p : config.map_paths) config.env.maps.push_back(load_map(p).grid);
  config.validate();
  require(!outputs.out_path.empty(), "--out", "a weights path", 0);

  const std::string stem = stem_of(outputs.out_path);
  const std::string checkpoint_dir = stem + "_checkpoint";
  const std::string best_path = stem + "_best.safetensors";
  if (const auto parent = std::filesystem::path(outputs.out_path).parent_path(); !parent.empty())
    std::filesystem::create_directories(parent);

  Rng init_rng = Rng::derive(config.seed, 1);
  Td3 td3(config.td3, init_rng);
  std::int64_t step = 0;
  std::int64_t episode = 0;
  double best_success = -1.0;
  if (!outputs.resume_dir.empty()) {
    td3.load_checkpoint(outputs.resume_dir);
    const std::string state_path = outputs.resume_dir + "/trainer.json";
    std::ifstream f(state_path);
    if (!f) throw FileError(state_path, "missing trainer state of the checkpoint");
    try {
      nlohmann::json j;
      f >> j;
      step = j.at("step").get<std::int64_t>();
      episode = j.at("episode").get<std::int64_t>();
      best_success = j.value("best_success", -1.0);
    } catch (const nlohmann::json::exception& e) {
      throw FormatError(state_path, e.what());
    }
    log << "resumed from " << outputs.resume_dir << " at step " << step << ", episode " << episode << "\n";
  }
  // Reseeded from the step so a resumed run draws fresh (not repeated) noise.
  Rng rng = Rng::derive(config.seed, 1000 + static_cast<std::uint64_t>(step));

  const bool append = !outputs.resume_dir.empty();
  std::ofstream episodes_csv = open_csv(stem + "_episodes.csv", append,
                                        {"episode", "step", "outcome", "return", "length", "time_s", "goal_distance"});
  std::ofstream losses_csv = open_csv(stem + "_losses.csv", append, {"step", "critic_loss", "actor_loss", "sigma"});
  std::ofstream eval_csv = open_csv(stem + "_eval.csv", append,
                                    {"step", "episodes", "success_rate", "collision_rate", "timeout_rate", "mean_time_s",
                                     "mean_return"});

  NavEnv env(config.env);
  NavEnvConfig eval_env_config = config.env;
  if (config.eval_dynamic_obstacles >= 0) eval_env_config.sim.obstacles.count = config.eval_dynamic_obstacles;
  NavEnv eval_env(eval_env_config);
  // Checkpoints are picked on this stream; `fhdrl_train --eval` defaults to the stream of the run's
  // seed itself, so the figures reported for a shipped checkpoint never come from the episodes
  // that chose it.
  const std::uint64_t eval_seed = selection_evaluation_seed(config.seed);
  const CommandLimits limits = command_limits(config.env.observation);
  std::unique_ptr<DynamicShield> shield, eval_shield;
  if (config.shield) {
    shield = std::make_unique<DynamicShield>(DynamicShieldConfig{}, limits);
    eval_shield = std::make_unique<DynamicShield>(DynamicShieldConfig{}, limits);
  }

  auto save_actor = [&](const std::string& path) {
    save_mlp(td3.actor(), path, training_metadata(config, outputs.command_line, step));
  };
  auto evaluate = [&]() {
    EvalResult r = evaluate_actor(td3.actor(), eval_env, config.eval_episodes, eval_seed, eval_shield.get());
    eval_csv << csv_row({std::to_string(step), std::to_string(r.episodes), fmt(r.success_rate()),
                         fmt(r.collision_rate()), fmt(r.timeout_rate()), fmt(r.mean_time_s), fmt(r.mean_return)});
    eval_csv.flush();
    log << "eval step " << step << " " << r.to_json() << "\n";
    // Ties go to the later policy: it has seen more data.
    if (r.success_rate() - 0.5 * r.collision_rate() >= best_success) {
      best_success = r.success_rate() - 0.5 * r.collision_rate();
      save_actor(best_path);
      log << "  new best -> " << best_path << "\n";
    }
    log.flush();
    return r;
  };
  auto checkpoint = [&]() {
    td3.save_checkpoint(checkpoint_dir);
    nlohmann::json j;
    j["step"] = step;
    j["episode"] = episode;
    j["best_success"] = best_success;
    std::ofstream f(checkpoint_dir + "/trainer.json");
    f << j.dump() << "\n";
    if (!f) throw FileError(checkpoint_dir + "/trainer.json", "cannot write");
    save_actor(outputs.out_path);
  };

  const int obs_dim = config.td3.obs_dim;
  std::vector<float> obs(static_cast<std::size_t>(obs_dim));
  float action[2];
  std::deque<int> recent;  // 1 = goal, over the last 100 episodes
  double return_sum_window = 0.0;
  int episodes_window = 0;
  Td3Losses last_losses;
  const auto t0 = std::chrono::steady_clock::now();
  auto window_start = t0;
  std::int64_t updates_window = 0;

  auto start_episode = [&]() {
    if (config.curriculum_steps > 0) {
      const double f = std::min(1.0, static_cast<double>(step) / static_cast<double>(config.curriculum_steps));
      env.set_goal_max(config.curriculum_goal_max + f * (config.env.goal_max - config.curriculum_goal_max));
    }
    const float* o = env.reset(training_episode_seed(config.seed, static_cast<std::uint64_t>(episode)));
    std::copy(o, o + obs_dim, obs.begin());
    if (shield) shield->reset();
  };
  start_episode();
  double ret = 0.0;
  while (step < config.total_steps) {
    if (step < config.start_steps) {
      action[0] = static_cast<float>(rng.uniform(-1.0, 1.0));
      action[1] = static_cast<float>(rng.uniform(-1.0, 1.0));
    } else {
      td3.act(obs.data(), action);
      config.noise.apply(action, 2, step, rng);
    }
    if (shield) shield_action(*shield, env, action);
    const NavStep s = env.step(action);
    td3.add_transition(obs.data(), action, static_cast<float>(s.reward), s.obs, s.terminal);
    std::copy(s.obs, s.obs + obs_dim, obs.begin());
    ret += s.reward;
    ++step;
    for (int u = 0; u < config.updates_per_step; ++u) {
      const Td3Losses l = td3.update(rng);
      if (l.critic_updated) {
        ++updates_window;
        last_losses.critic_loss = l.critic_loss;
        last_losses.critic_updated = true;
      }
      if (l.actor_updated) last_losses.actor_loss = l.actor_loss;
    }
    if (s.outcome != EpisodeOutcome::Running) {
      episodes_csv << csv_row({std::to_string(episode), std::to_string(step), outcome_name(s.outcome), fmt(ret),
                               std::to_string(env.steps()), fmt(env.elapsed()), fmt(env.goal_distance())});
      recent.push_back(s.outcome == EpisodeOutcome::Goal ? 1 : 0);
      if (recent.size() > 100) recent.pop_front();
      return_sum_window += ret;
      ++episodes_window;
      ++episode;
      ret = 0.0;
      start_episode();
    }
    if (step % config.log_every == 0) {
      const auto now = std::chrono::steady_clock::now();
      const double window_s = std::chrono::duration<double>(now - window_start).count();
      const double total_s = std::chrono::duration<double>(now - t0).count();
      int goals = 0;
      for (const int g : recent) goals += g;
      char line[256];
      std::snprintf(line, sizeof line,
                    "step %lld/%lld episodes %lld success(last %zu) %.2f mean_return %.2f critic %.4g actor %.4g "
                    "updates/s %.0f sigma %.3f goal_max %.2f elapsed %.0f s\n",
                    static_cast<long long>(step), static_cast<long long>(config.total_steps),
                    static_cast<long long>(episode), recent.size(),
                    recent.empty() ? 0.0 : static_cast<double>(goals) / recent.size(),
                    episodes_window ? return_sum_window / episodes_window : 0.0, last_losses.critic_loss,
                    last_losses.actor_loss, window_s > 0 ? updates_window / window_s : 0.0,
                    step < config.start_steps ? 1.0 : config.noise.sigma(step), env.goal_max(), total_s);
      log << line;
      log.flush();
      losses_csv << csv_row({std::to_string(step), fmt(last_losses.critic_loss), fmt(last_losses.actor_loss),
                             fmt(config.noise.sigma(step))});
      losses_csv.flush();
      episodes_csv.flush();
      return_sum_window = 0.0;
      episodes_window = 0;
      updates_window = 0;
      window_start = now;
    }
    if (config.eval_every > 0 && step % config.eval_every == 0 && step < config.total_steps) evaluate();
    if (config.checkpoint_every > 0 && step % config.checkpoint_every == 0) checkpoint();
  }
  const EvalResult final_result = evaluate();
  if (config.checkpoint_every > 0) checkpoint();
  save_actor(outputs.out_path);
  return final_result;
}

}  // namespace fhdrl
