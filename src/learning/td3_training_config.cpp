#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/learning/td3_training_config.hpp>

#include "io/sim_config_fields.hpp"
#include "io/yaml_sections.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <unistd.h>

namespace fhdrl {

namespace {

// Floats of an MLP's weights and biases.
double mlp_parameters(int inputs, const std::vector<int>& hidden, int outputs) {
  double n = 0.0;
  int width = inputs;
  for (const int h : hidden) {
    n += (static_cast<double>(width) + 1.0) * h;
    width = h;
  }
  return n + (static_cast<double>(width) + 1.0) * outputs;
}

// Refuses, before anything is allocated, a replay buffer or networks this machine cannot hold
// (they used to end in std::bad_alloc): each transition keeps s, s', a, r and done as floats; each
// network its weights, gradients, two Adam moments and a target copy (five copies), the critics
// twice over.
void require_fits_in_memory(const Td3Config& t) {
  const double replay = static_cast<double>(t.buffer_capacity) * (2.0 * t.obs_dim + t.act_dim + 2.0) * 4.0;
  const double actor = mlp_parameters(t.obs_dim, t.actor_hidden, t.act_dim) * 5.0 * 4.0;
  const double critics = 2.0 * mlp_parameters(t.obs_dim + t.act_dim, t.critic_hidden, 1) * 5.0 * 4.0;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return;  // unknown: let the allocation decide
  const double available = 0.8 * static_cast<double>(pages) * static_cast<double>(page);
  const double need = replay + actor + critics;
  if (need <= available) return;
  const char* field = replay >= actor + critics ? "td3.buffer_capacity" : "td3.actor_hidden / td3.critic_hidden";
  throw ParameterError(field, "needs about " + format_fixed(need / 1e9, 1) + " GB, more than the " +
                                  format_fixed(available / 1e9, 1) + " GB this machine can give (80 % of its memory)");
}

}  // namespace

void Td3TrainingConfig::validate() const {
  NavEnvConfig e = env;
  // The maps are loaded from map_paths when training starts; until then they stand for env.maps.
  if (e.maps.empty() && !map_paths.empty()) e.map_probability = 0.0;
  e.validate();
  require(env.map_probability == 0.0 || !env.maps.empty() || !map_paths.empty(), "env.map_probability",
          "0 when no maps are given", env.map_probability);
  Td3Config t = td3;
  t.obs_dim = env.observation.obs_dim();
  t.validate();
  require(td3.act_dim == 2, "td3.act_dim", "2 (v, omega)", td3.act_dim);
  require_fits_in_memory(t);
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

using yaml_sections::FieldTable;

void add_env_fields(FieldTable& t, Td3TrainingConfig& c) {
  NavEnvConfig& e = c.env;
  t.add("env", "arena_size", e.arena_size);
  t.add("env", "resolution", e.resolution);
  t.add("env", "min_boxes", e.min_boxes);
  t.add("env", "max_boxes", e.max_boxes);
  t.add("env", "box_min", e.box_min);
  t.add("env", "box_max", e.box_max);
  t.add("env", "max_walls", e.max_walls);
  t.add("env", "wall_min", e.wall_min);
  t.add("env", "wall_max", e.wall_max);
  t.add("env", "maps", c.map_paths);
  t.add("env", "map_probability", e.map_probability);
  t.add("env", "goal_min", e.goal_min);
  t.add("env", "goal_max", e.goal_max);
  t.add("env", "goal_tolerance", e.goal_tolerance);
  t.add("env", "collision_range", e.collision_range);
  t.add("env", "start_clearance", e.start_clearance);
  t.add("env", "action_period", e.action_period);
  t.add("env", "episode_time", e.episode_time);
}

void add_observation_fields(FieldTable& t, PolicyObservationConfig& o) {
  t.add("observation", "sectors", o.sectors);
  t.add("observation", "range_max", o.range_max);
  t.add("observation", "goal_distance_max", o.goal_distance_max);
  t.add("observation", "max_v", o.max_v);
  t.add("observation", "max_omega", o.max_omega);
  t.add("observation", "max_reverse_v", o.max_reverse_v);
  t.add("observation", "closing_rate", o.closing_rate);
  t.add("observation", "closing_scale", o.closing_scale);
}

void add_reward_fields(FieldTable& t, RewardConfig& r) {
  t.add_enum(
      "reward", "kind", r.kind, [](const std::string& v) { return parse_reward_kind(v, "reward.kind"); },
      reward_kind_name);
  t.add("reward", "paper_scale", r.paper_scale);
  t.add("reward", "paper_denominator_min", r.paper_denominator_min);
  t.add("reward", "progress_gain", r.progress_gain);
  t.add("reward", "turn_cost", r.turn_cost);
  t.add("reward", "time_cost", r.time_cost);
  t.add("reward", "proximity_range", r.proximity_range);
  t.add("reward", "proximity_cost", r.proximity_cost);
  t.add("reward", "approach_cost", r.approach_cost);
  t.add("reward", "approach_range", r.approach_range);
  t.add("reward", "approach_speed", r.approach_speed);
  t.add("reward", "goal_reward", r.goal_reward);
  t.add("reward", "collision_penalty", r.collision_penalty);
  t.add("reward", "drl_goal_reward", r.drl_goal_reward);
  t.add("reward", "drl_collision_penalty", r.drl_collision_penalty);
}

void add_td3_fields(FieldTable& t, Td3Config& c) {
  t.add("td3", "act_dim", c.act_dim);
  t.add("td3", "actor_hidden", c.actor_hidden);
  t.add("td3", "critic_hidden", c.critic_hidden);
  t.add("td3", "actor_lr", c.actor_lr);
  t.add("td3", "critic_lr", c.critic_lr);
  t.add("td3", "gamma", c.gamma);
  t.add("td3", "tau", c.tau);
  t.add("td3", "policy_noise", c.policy_noise);
  t.add("td3", "noise_clip", c.noise_clip);
  t.add("td3", "policy_delay", c.policy_delay);
  t.add("td3", "batch_size", c.batch_size);
  t.add("td3", "buffer_capacity", c.buffer_capacity);
}

void add_schedule_fields(FieldTable& t, Td3TrainingConfig& c) {
  t.add("noise", "sigma_start", c.noise.sigma_start);
  t.add("noise", "sigma_min", c.noise.sigma_min);
  t.add("noise", "decay_steps", c.noise.decay_steps);
  t.add("training", "total_steps", c.total_steps);
  t.add("training", "start_steps", c.start_steps);
  t.add("training", "updates_per_step", c.updates_per_step);
  t.add("training", "curriculum_goal_max", c.curriculum_goal_max);
  t.add("training", "curriculum_steps", c.curriculum_steps);
  t.add("training", "eval_every", c.eval_every);
  t.add("training", "eval_episodes", c.eval_episodes);
  t.add("training", "eval_dynamic_obstacles", c.eval_dynamic_obstacles);
  t.add("training", "shield", c.shield);
  t.add("training", "checkpoint_every", c.checkpoint_every);
  t.add("training", "log_every", c.log_every);
  t.add("training", "seed", c.seed);
}

// The one table of keys: the loader applies it and td3_training_config_fields() lists it.
FieldTable field_table(Td3TrainingConfig& c) {
  FieldTable t;
  add_env_fields(t, c);
  yaml_sections::add_sim_fields(t, c.env.sim);
  yaml_sections::add_obstacle_fields(t, c.env.sim.obstacles);
  yaml_sections::add_odometry_fields(t, c.env.sim.odometry);
  add_observation_fields(t, c.env.observation);
  add_reward_fields(t, c.env.reward);
  add_td3_fields(t, c.td3);
  add_schedule_fields(t, c);
  return t;
}

}  // namespace

Td3TrainingConfig load_td3_training_config(const std::string& yaml_path, Td3TrainingConfig c) {
  const YAML::Node root = yaml_sections::load_file(yaml_path, "TD3 training config");
  if (!root.IsNull()) yaml_sections::apply(root, field_table(c).sections(), yaml_path);
  try {
    c.validate();
  } catch (const ParameterError& e) {
    throw FormatError(yaml_path, e.what());
  }
  return c;
}

std::vector<std::pair<std::string, std::string>> td3_training_config_fields(const Td3TrainingConfig& config) {
  Td3TrainingConfig copy = config;
  return field_table(copy).values();
}

std::vector<std::string> yaml_keys_in(const std::string& yaml_path) {
  const YAML::Node root = yaml_sections::load_file(yaml_path, "YAML file");
  std::vector<std::string> keys;
  if (!root.IsMap()) return keys;
  for (const auto& section : root) {
    if (!section.second.IsMap())
      throw FormatError(yaml_path, "section '" + section.first.as<std::string>() + "' must be a mapping");
    for (const auto& entry : section.second)
      keys.push_back(section.first.as<std::string>() + "." + entry.first.as<std::string>());
  }
  return keys;
}

void load_env_maps(NavEnvConfig& env, const std::vector<std::string>& map_paths) {
  env.maps.clear();
  for (const auto& p : map_paths) env.maps.push_back(load_map(p).grid);
}

}  // namespace fhdrl

namespace fhdrl {

Td3TrainingConfig td3_training_config(const std::string& yaml_path, const Td3TrainingOverrides& overrides) {
  Td3TrainingConfig config;
  if (!yaml_path.empty()) config = load_td3_training_config(yaml_path);
  if (overrides.total_steps) config.total_steps = *overrides.total_steps;
  if (overrides.dynamic_obstacles) config.env.sim.obstacles.count = *overrides.dynamic_obstacles;
  if (overrides.lidar_noise) config.env.sim.lidar.noise_stddev = *overrides.lidar_noise;
  if (overrides.lidar_dropout) config.env.sim.lidar.dropout = *overrides.lidar_dropout;
  config.validate();
  return config;
}

}  // namespace fhdrl
