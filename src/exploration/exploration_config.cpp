#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/exploration_config.hpp>

#include "exploration/yaml_sections.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>

namespace fhdrl {

void LoopConfig::validate() const {
  auto positive = [](double v, const char* field) { require(std::isfinite(v) && v > 0.0, field, "> 0", v); };
  auto non_negative = [](double v, const char* field) { require(std::isfinite(v) && v >= 0.0, field, ">= 0", v); };
  positive(control_hz, "loop.control_hz");
  positive(map_update_period_s, "loop.map_update_period_s");
  positive(reselect_period_s, "loop.reselect_period_s");
  non_negative(hysteresis, "loop.hysteresis");
  non_negative(hysteresis_abs, "loop.hysteresis_abs");
  non_negative(min_goal_time_s, "loop.min_goal_time_s");
  require(preemption_tabu_s >= 0.0, "loop.preemption_tabu_s", ">= 0 (.inf for ever)", preemption_tabu_s);
  require(max_strikes >= 1, "loop.max_strikes", ">= 1", max_strikes);
  positive(goal_match_radius_m, "loop.goal_match_radius_m");
  positive(goal_moved_m, "loop.goal_moved_m");
  positive(replan_period_s, "loop.replan_period_s");
  non_negative(blacklist_radius_m, "loop.blacklist_radius_m");
  positive(progress_distance_m, "loop.progress_distance_m");
  positive(progress_timeout_s, "loop.progress_timeout_s");
  require(max_recoveries >= 0, "loop.max_recoveries", ">= 0", max_recoveries);
  non_negative(termination_confirm_s, "loop.termination_confirm_s");
  positive(time_limit_s, "loop.time_limit_s");
  positive(timeline_period_s, "loop.timeline_period_s");
  non_negative(trajectory_spacing_m, "loop.trajectory_spacing_m");
}

void ExplorationConfig::validate() const {
  sim.validate();
  mapping.validate();
  inflation.validate();
  frontier.validate();
  heuristic.validate();
  planner.validate();
  controller.validate();
  td3.validate();
  loop.validate();
  const double steps = sim.physics_hz / loop.control_hz;
  require(std::abs(steps - std::round(steps)) < 1e-9 && steps >= 1.0, "loop.control_hz",
          "a divisor of sim.physics_hz (" + std::to_string(sim.physics_hz) + ")", loop.control_hz);
  if (mapper != "logodds" && mapper != "octomap")
    throw ParameterError("mapping.backend", "must be logodds or octomap, got " + mapper);
}

namespace {

// One table of YAML keys per section: adding a field means adding one line here.
using yaml_sections::Section;
using yaml_sections::set;

std::map<std::string, Section> sections(ExplorationConfig& c) {
  std::map<std::string, Section> s;
  s["sim"] = {{"physics_hz", set(c.sim.physics_hz)},
              {"velocity_iterations", set(c.sim.velocity_iterations)},
              {"position_iterations", set(c.sim.position_iterations)},
              {"treat_unknown_as_solid", set(c.sim.treat_unknown_as_solid)}};
  s["robot"] = {{"length", set(c.sim.robot.length)},           {"width", set(c.sim.robot.width)},
                {"disc_footprint", set(c.sim.robot.disc_footprint)}, {"max_v", set(c.sim.robot.max_v)},
                {"max_omega", set(c.sim.robot.max_omega)},     {"max_accel_v", set(c.sim.robot.max_accel_v)},
                {"max_accel_omega", set(c.sim.robot.max_accel_omega)}};
  s["lidar"] = {{"beams", set(c.sim.lidar.beams)},           {"range_min", set(c.sim.lidar.range_min)},
                {"range_max", set(c.sim.lidar.range_max)},   {"rate_hz", set(c.sim.lidar.rate_hz)},
                {"noise_stddev", set(c.sim.lidar.noise_stddev)}, {"dropout", set(c.sim.lidar.dropout)},
                {"use_broadphase", set(c.sim.lidar.use_broadphase)}};
  s["obstacles"] = {{"count", set(c.sim.obstacles.count)},
                    {"size", set(c.sim.obstacles.size)},
                    {"speed", set(c.sim.obstacles.speed)},
                    {"min_start_distance", set(c.sim.obstacles.min_start_distance)},
                    {"shape", [&c](const YAML::Node& n) {
                       const auto v = n.as<std::string>();
                       if (v != "box" && v != "cylinder") throw ParameterError("obstacles.shape", "must be box or cylinder, got " + v);
                       c.sim.obstacles.shape = v == "box" ? DynamicObstaclesConfig::Shape::Box : DynamicObstaclesConfig::Shape::Cylinder;
                     }},
                    {"motion", [&c](const YAML::Node& n) {
                       const auto v = n.as<std::string>();
                       if (v != "patrol" && v != "bounce") throw ParameterError("obstacles.motion", "must be patrol or bounce, got " + v);
                       c.sim.obstacles.motion = v == "patrol" ? DynamicObstaclesConfig::Motion::Patrol : DynamicObstaclesConfig::Motion::Bounce;
                     }}};
  s["mapping"] = {{"backend", set(c.mapper)},
                  {"prob_hit", set(c.mapping.prob_hit)},
                  {"prob_miss", set(c.mapping.prob_miss)},
                  {"clamp_min", set(c.mapping.clamp_min)},
                  {"clamp_max", set(c.mapping.clamp_max)},
                  {"occupancy_threshold", set(c.mapping.occupancy_threshold)}};
  s["inflation"] = {{"inscribed_radius", set(c.inflation.inscribed_radius)},
                    {"inflation_radius", set(c.inflation.inflation_radius)},
                    {"cost_scaling_factor", set(c.inflation.cost_scaling_factor)},
                    {"inflate_unknown", set(c.inflation.inflate_unknown)}};
  s["frontier"] = {{"min_size_m", set(c.frontier.min_size_m)},
                   {"goal_search_radius_m", set(c.frontier.goal_search_radius_m)},
                   {"start_search_radius_m", set(c.frontier.start_search_radius_m)},
                   {"max_wall_contact_fraction", set(c.frontier.max_wall_contact_fraction)}};
  s["heuristic"] = {{"selector", set(c.selector)},
                    {"alpha", set(c.heuristic.alpha)},
                    {"beta", set(c.heuristic.beta)},
                    {"gamma", set(c.heuristic.gamma)},
                    {"cfe_lambda", set(c.heuristic.cfe_lambda)},
                    {"cfe_sensor_range_m", set(c.heuristic.cfe_sensor_range_m)},
                    {"gdae_l1_m", set(c.heuristic.gdae_l1_m)},
                    {"gdae_l2_m", set(c.heuristic.gdae_l2_m)},
                    {"gdae_kernel_cells", set(c.heuristic.gdae_kernel_cells)}};
  s["planner"] = {{"cost_weight", set(c.planner.cost_weight)},
                  {"allow_unknown", set(c.planner.allow_unknown)},
                  {"unknown_cost", set(c.planner.unknown_cost)}};
  s["controller"] = {{"max_linear_vel", set(c.controller.max_linear_vel)},
                     {"max_angular_vel", set(c.controller.max_angular_vel)},
                     {"lookahead_time", set(c.controller.lookahead_time)},
                     {"min_lookahead_dist", set(c.controller.min_lookahead_dist)},
                     {"max_lookahead_dist", set(c.controller.max_lookahead_dist)},
                     {"goal_tolerance", set(c.controller.goal_tolerance)},
                     {"rotate_to_heading_min_angle", set(c.controller.rotate_to_heading_min_angle)}};
  s["td3_controller"] = {{"goal_mode", [&c](const YAML::Node& n) {
                            c.td3.goal_mode = parse_goal_mode(n.as<std::string>(), "td3_controller.goal_mode");
                          }},
                         {"lookahead", set(c.td3.lookahead)},
                         {"visible_carrot", set(c.td3.visible_carrot)},
                         {"min_lookahead", set(c.td3.min_lookahead)},
                         {"rotate_to_heading_angle", set(c.td3.rotate_to_heading_angle)},
                         {"rotate_to_heading_omega", set(c.td3.rotate_to_heading_omega)},
                         {"safety_filter", set(c.td3.safety_filter)},
                         {"safety_horizon_s", set(c.td3.safety_horizon_s)},
                         {"safety_distance", set(c.td3.safety_distance)},
                         {"safety_radius", set(c.td3.collision.robot_radius)},
                         {"dynamic_shield", set(c.td3.dynamic_shield.enabled)},
                         {"shield_horizon_s", set(c.td3.dynamic_shield.horizon_s)},
                         {"shield_margin", set(c.td3.dynamic_shield.margin)},
                         {"shield_reverse_steps", set(c.td3.dynamic_shield.reverse_steps)},
                         {"tracker_max_blob_width", set(c.td3.dynamic_shield.tracker.max_blob_width)},
                         {"tracker_min_speed", set(c.td3.dynamic_shield.tracker.min_speed)}};
  s["loop"] = {{"control_hz", set(c.loop.control_hz)},
               {"map_update_period_s", set(c.loop.map_update_period_s)},
               {"reselect_period_s", set(c.loop.reselect_period_s)},
               {"hysteresis", set(c.loop.hysteresis)},
               {"hysteresis_abs", set(c.loop.hysteresis_abs)},
               {"min_goal_time_s", set(c.loop.min_goal_time_s)},
               {"preemption_tabu_s", set(c.loop.preemption_tabu_s)},
               {"goal_match_radius_m", set(c.loop.goal_match_radius_m)},
               {"replan_period_s", set(c.loop.replan_period_s)},
               {"blacklist_radius_m", set(c.loop.blacklist_radius_m)},
               {"progress_timeout_s", set(c.loop.progress_timeout_s)},
               {"max_recoveries", set(c.loop.max_recoveries)},
               {"max_strikes", set(c.loop.max_strikes)},
               {"termination_confirm_s", set(c.loop.termination_confirm_s)},
               {"time_limit_s", set(c.loop.time_limit_s)}};
  return s;
}

}  // namespace

ExplorationConfig load_exploration_config(const std::string& yaml_path, const ExplorationConfig& base) {
  const YAML::Node root = yaml_sections::load_file(yaml_path, "config file");
  ExplorationConfig config = base;
  if (root.IsNull()) return config;
  yaml_sections::apply(root, sections(config), yaml_path);
  try {
    config.validate();
  } catch (const ParameterError& e) {
    throw FormatError(yaml_path, e.what());
  }
  return config;
}

}  // namespace fhdrl
