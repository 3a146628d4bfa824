#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/exploration/exploration_config.hpp>

#include "io/sim_config_fields.hpp"
#include "io/yaml_sections.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>

namespace fhdrl {

void LoopConfig::validate() const {
  auto positive = [](double v, const char* field) { require(std::isfinite(v) && v > 0.0, field, "> 0", v); };
  auto non_negative = [](double v, const char* field) { require(std::isfinite(v) && v >= 0.0, field, ">= 0", v); };
  require(std::isfinite(control_hz) && control_hz >= 1.0 && control_hz <= 1000.0, "loop.control_hz", "in [1, 1000] Hz",
          control_hz);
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
  require(std::isfinite(make_room_gap_m) && make_room_gap_m >= 0.0 && make_room_gap_m <= 1.0, "loop.make_room_gap_m",
          "in [0, 1] metres", make_room_gap_m);
  require(std::isfinite(make_room_speed) && make_room_speed > 0.0 && make_room_speed <= 1.0, "loop.make_room_speed",
          "in (0, 1] m/s", make_room_speed);
  require(std::isfinite(moving_obstacle_delay_s) && moving_obstacle_delay_s >= 0.0 && moving_obstacle_delay_s <= 3600.0,
          "loop.moving_obstacle_delay_s", "in [0, 3600] seconds", moving_obstacle_delay_s);
  require(std::isfinite(moving_obstacle_patience_s) && moving_obstacle_patience_s >= 0.0 &&
              moving_obstacle_patience_s <= 86400.0,
          "loop.moving_obstacle_patience_s", "in [0, 86400] seconds", moving_obstacle_patience_s);
  require(std::isfinite(moving_obstacle_wait_s) && moving_obstacle_wait_s >= 0.0 && moving_obstacle_wait_s <= 3600.0,
          "loop.moving_obstacle_wait_s", "in [0, 3600] seconds", moving_obstacle_wait_s);
  require(std::isfinite(time_limit_s) && time_limit_s >= 0.0, "loop.time_limit_s", ">= 0 seconds (0: from the map's area)",
          time_limit_s);
  require(std::isfinite(time_limit_per_m2_s) && time_limit_per_m2_s >= 0.0 && time_limit_per_m2_s <= 3600.0,
          "loop.time_limit_per_m2_s", "in [0, 3600] seconds per m²", time_limit_per_m2_s);
  require(completion_min_rate >= 0.0 && completion_min_rate <= 100.0, "loop.completion_min_rate",
          "in [0, 100] percent", completion_min_rate);
  positive(timeline_period_s, "loop.timeline_period_s");
  non_negative(trajectory_spacing_m, "loop.trajectory_spacing_m");
}

void ExplorationConfig::derive_from_robot() {
  const RobotDescription& r = sim.robot;
  inflation.inscribed_radius = r.footprint_radius;
  controller.inscribed_radius = inflation.inscribed_radius;
  controller.inflation_cost_scaling_factor = inflation.cost_scaling_factor;
  controller.collision.robot_radius = r.footprint_radius;
  controller.max_linear_vel = r.max_v;
  controller.max_angular_vel = r.max_omega;
  controller.max_linear_accel = r.max_accel_v;
  controller.max_angular_accel = r.max_accel_omega;
  td3.collision.robot_radius = r.footprint_radius + kTd3SafetyRadiusMargin;
  // The box the simulator collides (none when it collides as the disc).
  for (CollisionCheckConfig* c : {&controller.collision, &td3.collision}) {
    c->footprint_length = r.disc_footprint ? 0.0 : r.length;
    c->footprint_width = r.disc_footprint ? 0.0 : r.width;
  }
  td3.dynamic_shield.robot_radius = r.footprint_radius;
  shield.robot_radius = r.footprint_radius;
  td3.goal_tolerance = controller.goal_tolerance;
}

namespace {

void require_equal(double a, const char* field_a, double b, const char* field_b) {
  if (a != b)
    throw ParameterError(field_a, "must equal " + std::string(field_b) + " (" + format_general(b) + "), got " +
                                      format_general(a));
}

void require_at_least(double a, const char* field_a, double b, const char* field_b) {
  if (!(a >= b))
    throw ParameterError(field_a, "must be >= " + std::string(field_b) + " (" + format_general(b) + "), got " +
                                      format_general(a));
}

void require_at_most(double a, const char* field_a, double b, const char* field_b) {
  if (!(a <= b))
    throw ParameterError(field_a, "must be <= " + std::string(field_b) + " (" + format_general(b) + "), got " +
                                      format_general(a));
}

// The parts that restate the robot or each other must agree with it.
void validate_agreement(const ExplorationConfig& c) {
  const RobotDescription& r = c.sim.robot;
  require_equal(c.controller.inscribed_radius, "controller.inscribed_radius", c.inflation.inscribed_radius,
                "inflation.inscribed_radius");
  require_equal(c.controller.inflation_cost_scaling_factor, "controller.inflation_cost_scaling_factor",
                c.inflation.cost_scaling_factor, "inflation.cost_scaling_factor");
  require_equal(c.td3.goal_tolerance, "td3_controller.goal_tolerance", c.controller.goal_tolerance,
                "controller.goal_tolerance");
  require_at_least(c.inflation.inscribed_radius, "inflation.inscribed_radius", r.footprint_radius,
                   "robot.footprint_radius");
  require_at_least(c.controller.collision.robot_radius, "controller.collision.robot_radius", r.footprint_radius,
                   "robot.footprint_radius");
  require_at_least(c.td3.collision.robot_radius, "td3_controller.collision.robot_radius", r.footprint_radius,
                   "robot.footprint_radius");
  require_at_least(c.td3.dynamic_shield.robot_radius, "td3_controller.dynamic_shield.robot_radius",
                   r.footprint_radius, "robot.footprint_radius");
  require_at_most(c.controller.max_linear_vel, "controller.max_linear_vel", r.max_v, "robot.max_v");
  require_at_most(c.controller.max_angular_vel, "controller.max_angular_vel", r.max_omega, "robot.max_omega");
  require_at_most(c.controller.max_linear_accel, "controller.max_linear_accel", r.max_accel_v, "robot.max_accel_v");
  require_at_most(c.controller.max_angular_accel, "controller.max_angular_accel", r.max_accel_omega,
                  "robot.max_accel_omega");
}

}  // namespace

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
  moved_obstacles.validate();
  shield.validate();
  const double steps = sim.physics_hz / loop.control_hz;
  require(std::abs(steps - std::round(steps)) < 1e-9 && steps >= 1.0, "loop.control_hz",
          "a divisor of sim.physics_hz (" + std::to_string(sim.physics_hz) + ")", loop.control_hz);
  if (mapper != "logodds" && mapper != "octomap")
    throw ParameterError("mapping.backend", "must be logodds or octomap, got " + mapper);
  validate_agreement(*this);
}

namespace {

using yaml_sections::FieldTable;

// Every field under the YAML key of its own name; a nested struct is a nested section. Adding a
// field means adding one line here (or in io/sim_config_fields.hpp for the simulator's), and the
// shipped-config test then asks for it in the YAMLs.
void add_map_fields(FieldTable& t, ExplorationConfig& c) {
  t.add("mapping", "backend", c.mapper);
  t.add("mapping", "prob_hit", c.mapping.prob_hit);
  t.add("mapping", "prob_miss", c.mapping.prob_miss);
  t.add("mapping", "clamp_min", c.mapping.clamp_min);
  t.add("mapping", "clamp_max", c.mapping.clamp_max);
  t.add("mapping", "occupancy_threshold", c.mapping.occupancy_threshold);
  t.add("mapping", "hit_extension", c.mapping.hit_extension);
  t.add("mapping", "range_noise_stddev", c.mapping.range_noise_stddev);
  t.add("inflation", "inscribed_radius", c.inflation.inscribed_radius);
  t.add("inflation", "inflation_radius", c.inflation.inflation_radius);
  t.add("inflation", "cost_scaling_factor", c.inflation.cost_scaling_factor);
  t.add("inflation", "inflate_unknown", c.inflation.inflate_unknown);
  t.add("frontier", "min_size_m", c.frontier.min_size_m);
  t.add("frontier", "goal_search_radius_m", c.frontier.goal_search_radius_m);
  t.add("frontier", "start_search_radius_m", c.frontier.start_search_radius_m);
  t.add("frontier", "max_wall_contact_fraction", c.frontier.max_wall_contact_fraction);
  t.add("frontier", "min_passage_m", c.frontier.min_passage_m);
  t.add("planner", "cost_weight", c.planner.cost_weight);
  t.add("planner", "allow_unknown", c.planner.allow_unknown);
  t.add("planner", "unknown_cost", c.planner.unknown_cost);
  t.add("planner", "turn_clearance_m", c.planner.turn_clearance_m);
  t.add("planner", "turn_band_weight", c.planner.turn_band_weight);
}

void add_heuristic_fields(FieldTable& t, ExplorationConfig& c) {
  t.add("heuristic", "selector", c.selector);
  t.add("heuristic", "alpha", c.heuristic.alpha);
  t.add("heuristic", "beta", c.heuristic.beta);
  t.add("heuristic", "gamma", c.heuristic.gamma);
  t.add("heuristic", "cfe_lambda", c.heuristic.cfe_lambda);
  t.add("heuristic", "cfe_sensor_range_m", c.heuristic.cfe_sensor_range_m);
  t.add("heuristic", "gdae_l1_m", c.heuristic.gdae_l1_m);
  t.add("heuristic", "gdae_l2_m", c.heuristic.gdae_l2_m);
  t.add("heuristic", "gdae_kernel_cells", c.heuristic.gdae_kernel_cells);
  t.add("heuristic", "explore_lite_potential_scale", c.heuristic.explore_lite_potential_scale);
  t.add("heuristic", "explore_lite_gain_scale", c.heuristic.explore_lite_gain_scale);
  t.add("heuristic", "explore_lite_min_frontier_size_m", c.heuristic.explore_lite_min_frontier_size_m);
  t.add("heuristic", "gain_range_m", c.heuristic.gain_range_m);
  t.add("heuristic", "gain_rays", c.heuristic.gain_rays);
  t.add("heuristic", "gain_lambda", c.heuristic.gain_lambda);
  t.add("heuristic", "tour_min_gain_m2", c.heuristic.tour_min_gain_m2);
  t.add("heuristic", "tour_turn_cost_m_per_rad", c.heuristic.tour_turn_cost_m_per_rad);
  t.add("heuristic", "tour_exact_max", c.heuristic.tour_exact_max);
  t.add("heuristic", "tour_max_viewpoints", c.heuristic.tour_max_viewpoints);
  t.add("heuristic", "tour_distance_reuse", c.heuristic.tour_distance_reuse);
  t.add("heuristic", "tour_neighbours", c.heuristic.tour_neighbours);
}

void add_collision_fields(FieldTable& t, const std::string& section, CollisionCheckConfig& c) {
  t.add(section, "robot_radius", c.robot_radius);
  t.add(section, "unknown_is_obstacle", c.unknown_is_obstacle);
  t.add(section, "contact_margin", c.contact_margin);
}

void add_controller_fields(FieldTable& t, RppConfig& r) {
  const std::string s = "controller";
  t.add(s, "max_linear_vel", r.max_linear_vel);
  t.add(s, "max_angular_vel", r.max_angular_vel);
  t.add(s, "max_linear_accel", r.max_linear_accel);
  t.add(s, "max_angular_accel", r.max_angular_accel);
  t.add(s, "use_velocity_scaled_lookahead", r.use_velocity_scaled_lookahead);
  t.add(s, "lookahead_dist", r.lookahead_dist);
  t.add(s, "lookahead_time", r.lookahead_time);
  t.add(s, "min_lookahead_dist", r.min_lookahead_dist);
  t.add(s, "max_lookahead_dist", r.max_lookahead_dist);
  t.add(s, "use_rotate_to_heading", r.use_rotate_to_heading);
  t.add(s, "rotate_to_heading_min_angle", r.rotate_to_heading_min_angle);
  t.add(s, "rotate_to_heading_angular_vel", r.rotate_to_heading_angular_vel);
  t.add(s, "regulated_linear_scaling_min_radius", r.regulated_linear_scaling_min_radius);
  t.add(s, "regulated_linear_scaling_min_speed", r.regulated_linear_scaling_min_speed);
  t.add(s, "use_cost_regulated_linear_velocity_scaling", r.use_cost_regulated_linear_velocity_scaling);
  t.add(s, "inscribed_radius", r.inscribed_radius);
  t.add(s, "inflation_cost_scaling_factor", r.inflation_cost_scaling_factor);
  t.add(s, "cost_scaling_dist", r.cost_scaling_dist);
  t.add(s, "cost_scaling_gain", r.cost_scaling_gain);
  t.add(s, "approach_velocity_scaling_dist", r.approach_velocity_scaling_dist);
  t.add(s, "min_approach_linear_velocity", r.min_approach_linear_velocity);
  t.add(s, "goal_tolerance", r.goal_tolerance);
  t.add(s, "max_allowed_time_to_collision", r.max_allowed_time_to_collision);
  add_collision_fields(t, s + ".collision", r.collision);
  t.add(s, "scan_stop_distance", r.scan_stop_distance);
}

void add_tracker_fields(FieldTable& t, const std::string& tk, MovingObstacleTrackerConfig& k) {
  t.add(tk, "segment_gap", k.segment_gap);
  t.add(tk, "max_blob_width", k.max_blob_width);
  t.add(tk, "min_blob_beams", k.min_blob_beams);
  t.add(tk, "occlusion_step", k.occlusion_step);
  t.add(tk, "gate", k.gate);
  t.add(tk, "max_speed", k.max_speed);
  t.add(tk, "velocity_window", k.velocity_window);
  t.add(tk, "min_speed", k.min_speed);
  t.add(tk, "min_age", k.min_age);
  t.add(tk, "max_missed", k.max_missed);
  t.add(tk, "free_space_scans", k.free_space_scans);
  t.add(tk, "free_margin", k.free_margin);
  t.add(tk, "min_radius", k.min_radius);
}

void add_shield_fields(FieldTable& t, const std::string& s, DynamicShieldConfig& d) {
  t.add(s, "enabled", d.enabled);
  t.add(s, "horizon_s", d.horizon_s);
  t.add(s, "time_step", d.time_step);
  t.add(s, "robot_radius", d.robot_radius);
  t.add(s, "margin", d.margin);
  t.add(s, "static_margin", d.static_margin);
  t.add(s, "static_range", d.static_range);
  t.add(s, "speed_steps", d.speed_steps);
  t.add(s, "reverse_steps", d.reverse_steps);
  t.add(s, "max_reverse_v", d.max_reverse_v);
  t.add(s, "omega_steps", d.omega_steps);
  add_tracker_fields(t, s + ".tracker", d.tracker);
}

void add_moved_obstacle_fields(FieldTable& t, MovedObstacleEraserConfig& m) {
  t.add("moved_obstacles", "enabled", m.enabled);
  t.add("moved_obstacles", "forget_after_s", m.forget_after_s);
  t.add("moved_obstacles", "recent_s", m.recent_s);
  add_tracker_fields(t, "moved_obstacles.tracker", m.tracker);
}

// The observation is not here: it is read from the weights file the controller loads.
void add_td3_fields(FieldTable& t, Td3ControllerConfig& d) {
  const std::string s = "td3_controller";
  t.add_enum(
      s, "goal_mode", d.goal_mode,
      [](const std::string& v) { return parse_goal_mode(v, "td3_controller.goal_mode"); },
      [](Td3ControllerConfig::GoalMode v) { return to_string(v); });
  t.add(s, "lookahead", d.lookahead);
  t.add(s, "visible_carrot", d.visible_carrot);
  t.add(s, "min_lookahead", d.min_lookahead);
  t.add(s, "goal_tolerance", d.goal_tolerance);
  t.add(s, "rotate_to_heading_angle", d.rotate_to_heading_angle);
  t.add(s, "rotate_to_heading_omega", d.rotate_to_heading_omega);
  t.add(s, "action_period", d.action_period);
  t.add(s, "safety_filter", d.safety_filter);
  t.add(s, "safety_horizon_s", d.safety_horizon_s);
  t.add(s, "safety_distance", d.safety_distance);
  t.add(s, "handover_after_s", d.handover_after_s);
  t.add(s, "handover_distance", d.handover_distance);
  add_collision_fields(t, s + ".collision", d.collision);
  add_shield_fields(t, "td3_controller.dynamic_shield", d.dynamic_shield);
}

void add_loop_fields(FieldTable& t, LoopConfig& l) {
  t.add("loop", "control_hz", l.control_hz);
  t.add("loop", "map_update_period_s", l.map_update_period_s);
  t.add("loop", "reselect_period_s", l.reselect_period_s);
  t.add("loop", "hysteresis", l.hysteresis);
  t.add("loop", "hysteresis_abs", l.hysteresis_abs);
  t.add("loop", "min_goal_time_s", l.min_goal_time_s);
  t.add("loop", "preemption_tabu_s", l.preemption_tabu_s);
  t.add("loop", "goal_match_radius_m", l.goal_match_radius_m);
  t.add("loop", "goal_moved_m", l.goal_moved_m);
  t.add("loop", "replan_period_s", l.replan_period_s);
  t.add("loop", "blacklist_radius_m", l.blacklist_radius_m);
  t.add("loop", "progress_distance_m", l.progress_distance_m);
  t.add("loop", "progress_timeout_s", l.progress_timeout_s);
  t.add("loop", "max_recoveries", l.max_recoveries);
  t.add("loop", "max_strikes", l.max_strikes);
  t.add("loop", "termination_confirm_s", l.termination_confirm_s);
  t.add("loop", "time_limit_s", l.time_limit_s);
  t.add("loop", "time_limit_per_m2_s", l.time_limit_per_m2_s);
  t.add("loop", "completion_min_rate", l.completion_min_rate);
  t.add("loop", "return_to_start", l.return_to_start);
  t.add("loop", "stopping_guard", l.stopping_guard);
  t.add("loop", "escape", l.escape);
  t.add("loop", "escape_repeated_stall", l.escape_repeated_stall);
  t.add("loop", "retrace", l.retrace);
  t.add("loop", "make_room", l.make_room);
  t.add("loop", "make_room_gap_m", l.make_room_gap_m);
  t.add("loop", "make_room_speed", l.make_room_speed);
  t.add("loop", "moving_obstacle_delay_s", l.moving_obstacle_delay_s);
  t.add("loop", "moving_obstacle_patience_s", l.moving_obstacle_patience_s);
  t.add("loop", "moving_obstacle_wait_s", l.moving_obstacle_wait_s);
  t.add("loop", "timeline_period_s", l.timeline_period_s);
  t.add("loop", "trajectory_spacing_m", l.trajectory_spacing_m);
}

FieldTable field_table(ExplorationConfig& c) {
  FieldTable t;
  yaml_sections::add_sim_fields(t, c.sim);
  yaml_sections::add_odometry_fields(t, c.sim.odometry);
  yaml_sections::add_localization_fields(t, c.sim.localization);
  yaml_sections::add_obstacle_fields(t, c.sim.obstacles);
  add_map_fields(t, c);
  add_heuristic_fields(t, c);
  add_controller_fields(t, c.controller);
  add_td3_fields(t, c.td3);
  add_moved_obstacle_fields(t, c.moved_obstacles);
  add_shield_fields(t, "dynamic_shield", c.shield);
  add_loop_fields(t, c.loop);
  return t;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> exploration_config_fields(const ExplorationConfig& config) {
  ExplorationConfig copy = config;
  return field_table(copy).values();
}

ExplorationConfig read_exploration_keys(const std::string& yaml_path, const ExplorationConfig& base) {
  const YAML::Node root = yaml_sections::load_file(yaml_path, "config file");
  ExplorationConfig config = base;
  if (!root.IsNull()) yaml_sections::apply(root, field_table(config).sections(), yaml_path);
  return config;
}

namespace {

bool states(const YAML::Node& root, const char* section, const char* key) {
  return root[section] && root[section].IsMap() && root[section][key];
}

}  // namespace

ExplorationConfig load_exploration_config(const std::string& yaml_path, const ExplorationConfig& base) {
  const YAML::Node root = yaml_sections::load_file(yaml_path, "config file");
  ExplorationConfig config = base;
  if (root.IsNull()) return config;
  if (!root.IsMap()) throw FormatError(yaml_path, "expected a mapping of sections at the top level");
  // The robot first: what it implies (radii, limits) becomes the default the other sections override.
  YAML::Node rest = YAML::Clone(root);
  if (root["robot"]) {
    YAML::Node robot_only(YAML::NodeType::Map);
    robot_only["robot"] = root["robot"];
    rest.remove("robot");
    yaml_sections::apply(robot_only, field_table(config).sections(), yaml_path);
    config.derive_from_robot();
  }
  yaml_sections::apply(rest, field_table(config).sections(), yaml_path);
  // Copies follow their source unless the file states them (then they must agree, see validate).
  if (!states(root, "controller", "inscribed_radius")) config.controller.inscribed_radius = config.inflation.inscribed_radius;
  if (!states(root, "controller", "inflation_cost_scaling_factor"))
    config.controller.inflation_cost_scaling_factor = config.inflation.cost_scaling_factor;
  if (!states(root, "td3_controller", "goal_tolerance")) config.td3.goal_tolerance = config.controller.goal_tolerance;
  // The sensor model allows for the noise of the lidar the simulator models.
  if (!states(root, "mapping", "range_noise_stddev")) config.mapping.range_noise_stddev = config.sim.lidar.noise_stddev;
  try {
    config.validate();
  } catch (const ParameterError& e) {
    throw FormatError(yaml_path, e.what());
  }
  return config;
}

}  // namespace fhdrl
