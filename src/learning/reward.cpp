#include <fhdrl/core/error.hpp>
#include <fhdrl/learning/reward.hpp>

#include <algorithm>
#include <cmath>

namespace fhdrl {

RewardKind parse_reward_kind(const std::string& name, const std::string& field) {
  if (name == "paper") return RewardKind::Paper;
  if (name == "progress") return RewardKind::Progress;
  if (name == "drl_nav") return RewardKind::DrlNav;
  throw ParameterError(field, "unknown reward '" + name + "'; valid: paper, progress, drl_nav");
}

std::string reward_kind_name(RewardKind kind) {
  switch (kind) {
    case RewardKind::Paper: return "paper";
    case RewardKind::Progress: return "progress";
    case RewardKind::DrlNav: return "drl_nav";
  }
  return "?";
}

void RewardConfig::validate() const {
  require(std::isfinite(paper_scale) && paper_scale > 0.0, "reward.paper_scale", "> 0", paper_scale);
  require(std::isfinite(paper_denominator_min) && paper_denominator_min > 0.0, "reward.paper_denominator_min", "> 0",
          paper_denominator_min);
  require(std::isfinite(progress_gain) && progress_gain >= 0.0, "reward.progress_gain", ">= 0", progress_gain);
  require(std::isfinite(turn_cost) && turn_cost >= 0.0, "reward.turn_cost", ">= 0", turn_cost);
  require(std::isfinite(time_cost) && time_cost >= 0.0, "reward.time_cost", ">= 0", time_cost);
  require(std::isfinite(proximity_range) && proximity_range > 0.0, "reward.proximity_range", "> 0 metres",
          proximity_range);
  require(std::isfinite(proximity_cost) && proximity_cost >= 0.0, "reward.proximity_cost", ">= 0", proximity_cost);
  require(std::isfinite(approach_cost) && approach_cost >= 0.0, "reward.approach_cost", ">= 0", approach_cost);
  require(std::isfinite(approach_range) && approach_range > 0.0, "reward.approach_range", "> 0 metres",
          approach_range);
  require(std::isfinite(approach_speed) && approach_speed > 0.0, "reward.approach_speed", "> 0 m/s",
          approach_speed);
  require(std::isfinite(goal_reward), "reward.goal_reward", "finite", goal_reward);
  require(std::isfinite(collision_penalty), "reward.collision_penalty", "finite", collision_penalty);
  require(std::isfinite(drl_goal_reward), "reward.drl_goal_reward", "finite", drl_goal_reward);
  require(std::isfinite(drl_collision_penalty), "reward.drl_collision_penalty", "finite", drl_collision_penalty);
}

double compute_reward(const RewardConfig& c, const RewardInputs& in) {
  switch (c.kind) {
    case RewardKind::Paper: {
      // Algorithm 2: the terminal rewards replace the shaped sum on the step they occur.
      if (in.collided) return -2000.0 * c.paper_scale;
      if (in.reached) return 5000.0 * c.paper_scale;
      const double r_yaw = -std::abs(in.goal_angle);
      const double r_angular = -in.omega * in.omega;
      const double denominator = std::max(in.initial_distance + in.distance - 1.0, c.paper_denominator_min);
      const double r_distance = 2.0 * in.initial_distance / denominator;
      const double r_obstacle = in.min_range < 1.5 * in.collision_range ? -50.0 : 0.0;
      return (r_yaw + r_angular + r_distance + r_obstacle) * c.paper_scale;
    }
    case RewardKind::Progress: {
      if (in.collided) return c.collision_penalty;
      if (in.reached) return c.goal_reward;
      const double proximity =
          in.min_range < c.proximity_range ? (c.proximity_range - in.min_range) / c.proximity_range : 0.0;
      return c.progress_gain * (in.previous_distance - in.distance) - c.turn_cost * std::abs(in.omega) / in.max_omega -
             c.time_cost - c.proximity_cost * proximity - c.approach_cost * in.approach;
    }
    case RewardKind::DrlNav: {
      if (in.collided) return c.drl_collision_penalty;
      if (in.reached) return c.drl_goal_reward;
      const double proximity = in.min_range < 1.0 ? 1.0 - in.min_range : 0.0;
      return in.v / in.max_v / 2.0 - std::abs(in.omega) / in.max_omega / 2.0 - proximity / 2.0;
    }
  }
  return 0.0;
}

}  // namespace fhdrl
