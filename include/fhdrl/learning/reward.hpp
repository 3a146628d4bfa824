#pragma once
/// The step rewards of the navigation env: the paper's Algorithm 2, a progress form and the
/// DRL-robot-navigation form, each a pure function of what one step changed.
#include <string>

namespace fhdrl {

enum class RewardKind {
  Paper,     ///< FH-DRL Algorithm 2, multiplied by paper_scale
  Progress,  ///< k * (distance closed) - turn and time costs - proximity, terminal bonus / penalty
  DrlNav,    ///< DRL-robot-navigation: v - |omega|/2 - proximity/2, +-terminal
};

/// "paper" | "progress" | "drl_nav"; throws ParameterError(field) for another name.
RewardKind parse_reward_kind(const std::string& name, const std::string& field);
std::string reward_kind_name(RewardKind kind);

struct RewardConfig {
  RewardKind kind = RewardKind::Progress;
  // Paper (Algorithm 2) constants: +5000 goal, -2000 collision, -50 within 1.5 T_c.
  double paper_scale = 0.02;          ///< multiplies every paper term (5000 -> 100) to keep critic targets small
  double paper_denominator_min = 0.1; ///< guard of r_distance = 2 d_init / max(d_init + d - 1, this)
  // Progress form.
  double progress_gain = 10.0;        ///< per metre of goal distance closed
  double turn_cost = 0.1;             ///< per unit |omega| / max_omega per step
  double time_cost = 0.05;            ///< per step
  double proximity_range = 0.5;       ///< metres; below it a proximity cost grows linearly
  double proximity_cost = 1.0;        ///< at zero range, per step
  /// Approach cost: per step, approach_cost * the largest over lidar sectors of
  /// clamp(closing speed / approach_speed, 0, 1) * max(0, 1 - range / approach_range): something
  /// coming nearer fast and close costs before it hits (0 disables; the 24 sectors of observation).
  double approach_cost = 0.0;
  double approach_range = 1.0;        ///< metres
  double approach_speed = 0.5;        ///< m/s of closing speed that counts fully
  double goal_reward = 20.0;
  double collision_penalty = -30.0;
  // DrlNav form.
  double drl_goal_reward = 100.0;
  double drl_collision_penalty = -100.0;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// What the reward of one step depends on (metres, radians, commands in the robot frame).
struct RewardInputs {
  double goal_angle = 0.0;      ///< robot-frame goal bearing after the step, radians
  double v = 0.0;               ///< commanded linear velocity, m/s
  double omega = 0.0;           ///< commanded angular velocity, rad/s
  double max_v = 0.26;          ///< m/s
  double max_omega = 1.82;      ///< rad/s
  double initial_distance = 0;  ///< goal distance at the episode start, metres
  double previous_distance = 0; ///< goal distance before the step, metres
  double distance = 0;          ///< goal distance after the step, metres
  double min_range = 10.0;      ///< smallest lidar return after the step, metres
  double collision_range = 0.22;///< T_c, metres
  double approach = 0.0;        ///< in [0, 1]: see RewardConfig::approach_cost
  bool reached = false;
  bool collided = false;
};

/// The step reward of the configured form (unitless).
double compute_reward(const RewardConfig& config, const RewardInputs& in);

}  // namespace fhdrl
