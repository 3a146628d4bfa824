#include <fhdrl/control/regulated_pure_pursuit.hpp>
#include <fhdrl/control/td3_controller.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/nn/mlp_io.hpp>
#include <fhdrl/planning/path_utils.hpp>

#include <algorithm>
#include <cmath>

namespace fhdrl {

void Td3ControllerConfig::validate() const {
  observation.validate();
  require(std::isfinite(lookahead) && lookahead > 0.0, "td3_controller.lookahead", "> 0 metres", lookahead);
  require(std::isfinite(min_lookahead) && min_lookahead > 0.0 && min_lookahead <= lookahead,
          "td3_controller.min_lookahead", "in (0, lookahead] metres", min_lookahead);
  require(std::isfinite(goal_tolerance) && goal_tolerance > 0.0 && goal_tolerance <= kMaxGoalTolerance,
          "td3_controller.goal_tolerance", "in (0, 2] metres", goal_tolerance);
  require(std::isfinite(action_period) && action_period > 0.0, "td3_controller.action_period", "> 0 seconds",
          action_period);
  require(std::isfinite(rotate_to_heading_angle) && rotate_to_heading_angle >= 0.0,
          "td3_controller.rotate_to_heading_angle", ">= 0 radians", rotate_to_heading_angle);
  require(std::isfinite(rotate_to_heading_omega) && rotate_to_heading_omega > 0.0,
          "td3_controller.rotate_to_heading_omega", "> 0 rad/s", rotate_to_heading_omega);
  require(std::isfinite(safety_horizon_s) && safety_horizon_s > 0.0, "td3_controller.safety_horizon_s",
          "> 0 seconds", safety_horizon_s);
  require(std::isfinite(safety_distance) && safety_distance > 0.0, "td3_controller.safety_distance", "> 0 metres",
          safety_distance);
  require(std::isfinite(handover_after_s) && handover_after_s >= 0.0, "td3_controller.handover_after_s",
          ">= 0 seconds (0: off)", handover_after_s);
  require(std::isfinite(handover_distance) && handover_distance > 0.0, "td3_controller.handover_distance",
          "> 0 metres", handover_distance);
  collision.validate();
  dynamic_shield.validate();
}

Td3ControllerConfig::GoalMode parse_goal_mode(const std::string& name, const std::string& field) {
  if (name == "carrot") return Td3ControllerConfig::GoalMode::Carrot;
  if (name == "frontier") return Td3ControllerConfig::GoalMode::Frontier;
  throw ParameterError(field, "unknown goal mode '" + name + "'; valid: carrot, frontier");
}

const char* to_string(Td3ControllerConfig::GoalMode mode) {
  return mode == Td3ControllerConfig::GoalMode::Frontier ? "frontier" : "carrot";
}

namespace {

// m/s: a command the filter lets through ends a run of refusals only when it drives.
constexpr double kDrivingSpeed = 0.02;

const Td3ControllerConfig& validated(const Td3ControllerConfig& c) {
  c.validate();
  return c;
}

}  // namespace

Td3Controller::Td3Controller(Mlp actor, const std::map<std::string, std::string>& metadata,
                             const Td3ControllerConfig& config, const std::string& source)
    : config_(validated(config)),
      actor_(std::move(actor)),
      observation_(config_.observation),
      checker_(config_.collision),
      shield_(config_.dynamic_shield, command_limits(config_.observation)) {
  observation_.check_metadata(metadata, source);
  if (actor_.input_size() != observation_.obs_dim() || actor_.output_size() != 2)
    throw FormatError(source, "actor has " + std::to_string(actor_.input_size()) + " inputs and " +
                                  std::to_string(actor_.output_size()) + " outputs; the observation needs " +
                                  std::to_string(observation_.obs_dim()) + " inputs and 2 outputs (v, omega)");
  obs_.assign(static_cast<std::size_t>(observation_.obs_dim()), 0.0f);
}

std::unique_ptr<Td3Controller> Td3Controller::from_file(const std::string& path, const Td3ControllerConfig& config) {
  LoadedMlp loaded = load_mlp_with_metadata(path);
  // The file says how its observations are encoded; the rest of the config stays the caller's.
  Td3ControllerConfig adapted = config;
  adapted.observation = observation_config_from_metadata(loaded.metadata, path);
  return std::make_unique<Td3Controller>(std::move(loaded.mlp), loaded.metadata, adapted, path);
}

void Td3Controller::set_fallback(std::unique_ptr<Controller> fallback) {
  fallback_ = std::move(fallback);
  if (fallback_ && !path_.empty()) fallback_->set_path(path_);
}

void Td3Controller::set_path(const Path& path) {
  path_ = path;
  segment_ = 0;
  if (fallback_) fallback_->set_path(path);
  // A new plan is a new goal: act on the next control step instead of holding the old command.
  last_bucket_ = -1;
}

Vec2 Td3Controller::choose_goal(const Vec2& robot, const Costmap* costmap) {
  if (path_.empty()) return robot;
  if (config_.goal_mode == Td3ControllerConfig::GoalMode::Frontier) return path_.back();
  // Searching a few segments ahead of the last projection keeps progress monotone on looping paths.
  segment_ = project_onto_path(path_, robot, segment_, 8).segment;
  if (costmap == nullptr || !config_.visible_carrot) return carrot_point(path_, robot, config_.lookahead, segment_).point;
  for (double l = config_.lookahead; l > config_.min_lookahead + 1e-9; l -= 0.1) {
    const CarrotPoint c = carrot_point(path_, robot, l, segment_);
    if (segment_clear(*costmap, robot, c.point, Costmap::kInscribed)) return c.point;
  }
  return carrot_point(path_, robot, config_.min_lookahead, segment_).point;
}

void Td3Controller::reset() {
  path_.clear();
  segment_ = 0;
  last_bucket_ = -1;
  policy_command_ = action_command_ = sent_command_ = {};
  actions_ = interventions_ = rotations_ = shield_interventions_ = 0;
  observation_.reset_history();
  shield_.reset();
  if (fallback_) fallback_->reset();
  stalled_since_ = -1.0;
  turning_to_heading_ = shielded_ = false;
  handing_over_ = false;
  handover_travel_ = 0.0;
  handovers_ = 0;
}

std::int64_t Td3Controller::action_bucket(double time) const {
  return static_cast<std::int64_t>(std::floor(time / config_.action_period + 1e-6));
}

ControlOutput Td3Controller::fallback_step(const ControlInput& in) {
  const Vec2 robot = in.pose.position();
  handover_travel_ += (robot - last_position_).norm();
  last_position_ = robot;
  ControlOutput out;
  if (handover_travel_ >= config_.handover_distance) {
    handing_over_ = false;  // far enough: the policy drives again from its next action
    last_bucket_ = -1;
    stalled_since_ = -1.0;
    out.status = ControlOutput::Status::Blocked;
    return out;
  }
  out = fallback_->compute(in);
  if (out.status != ControlOutput::Status::Running) {
    handing_over_ = false;
    last_bucket_ = -1;
    return out;
  }
  // The tracker does not shield itself against moving obstacles; this controller promises to.
  if (config_.dynamic_shield.enabled) {
    const auto bucket = action_bucket(in.time);
    if (bucket != last_bucket_) {
      last_bucket_ = bucket;
      shield_.observe(*in.scan, in.pose, in.time);
    }
    out.command = shield_.filter(out.command, in.pose);
    shield_interventions_ += shield_.intervened();
  }
  sent_command_ = out.command;
  return out;
}

ControlOutput Td3Controller::compute(const ControlInput& in) {
  ControlOutput out;
  if (path_.empty() || in.scan == nullptr) {
    out.status = ControlOutput::Status::Blocked;  // nothing to follow or nothing seen: stop
    sent_command_ = {};
    return out;
  }
  const Vec2 robot = in.pose.position();
  if ((path_.back() - robot).norm() < config_.goal_tolerance) {
    out.status = ControlOutput::Status::GoalReached;
    sent_command_ = {};
    last_bucket_ = -1;
    return out;
  }
  if (handing_over_) {
    const ControlOutput out = fallback_step(in);
    if (handing_over_ || out.status == ControlOutput::Status::GoalReached) return out;
  }
  // Act once per scan period, on the first control step after a scan, as the policy was trained.
  const auto bucket = action_bucket(in.time);
  if (bucket != last_bucket_) {
    last_bucket_ = bucket;
    last_goal_ = choose_goal(robot, in.costmap);
    const Vec2 to_goal = last_goal_ - robot;
    const double bearing = wrap_angle(std::atan2(to_goal.y(), to_goal.x()) - in.pose.yaw);
    // Only where the circumscribed disc is clear: the box footprint's corners sweep that disc when
    // turning on the spot, and the policy drives closer to walls than the disc.
    const bool may_rotate = in.costmap == nullptr || !checker_.in_collision(*in.costmap, robot);
    // Built on every action period, also when rotating, so the closing rate spans one period.
    observation_.build(*in.scan, in.pose, last_goal_, sent_command_, obs_.data());
    if (config_.rotate_to_heading_angle > 0.0 && std::abs(bearing) > config_.rotate_to_heading_angle && may_rotate) {
      const double omega = std::min(config_.rotate_to_heading_omega, config_.observation.max_omega);
      policy_command_ = {0.0, std::clamp(2.0 * bearing, -omega, omega)};
      ++rotations_;
      turning_to_heading_ = true;
    } else {
      turning_to_heading_ = false;
      actor_.forward(obs_.data(), action_);
      policy_command_ = observation_.action_to_command(action_);
      ++actions_;
    }
    shield_.observe(*in.scan, in.pose, in.time);
    action_command_ = shield_.filter(policy_command_, in.pose);
    shielded_ = shield_.intervened();
    shield_interventions_ += shielded_;
  }
  out.command = action_command_;
  if (config_.safety_filter && in.costmap != nullptr &&
      checker_.trajectory_collides(*in.costmap, in.pose, out.command, config_.safety_horizon_s,
                                   config_.safety_distance)) {
    ++interventions_;
    out.status = ControlOutput::Status::Blocked;
    const Twist turn{0.0, out.command.omega};
    // The turn alone, where the disc is clear and the box's corners sweep no lethal cell doing it.
    const bool turn_ok = !checker_.in_collision(*in.costmap, robot) &&
                         !checker_.trajectory_collides(*in.costmap, in.pose, turn, config_.safety_horizon_s,
                                                       config_.safety_distance);
    out.command = turn_ok ? turn : Twist{};
    if (stalled_since_ < 0.0) stalled_since_ = in.time;
  } else if (std::abs(out.command.v) > kDrivingSpeed || turning_to_heading_ || shielded_) {
    stalled_since_ = -1.0;  // driving, turning to face the goal or waiting for a moving obstacle
  } else if (stalled_since_ < 0.0) {
    stalled_since_ = in.time;  // the policy stands (it may turn on the spot: that is no way through)
  }
  // For handover_after_s nothing that drives has got through: the filter kept refusing, or the
  // policy stood where the walls are close (it was trained to keep clear of them). The tracker
  // drives for a while.
  if (fallback_ && config_.handover_after_s > 0.0 && stalled_since_ >= 0.0 &&
      in.time - stalled_since_ >= config_.handover_after_s - 1e-9) {
    handing_over_ = true;
    ++handovers_;
    handover_travel_ = 0.0;
    last_position_ = robot;
    const ControlOutput tracked = fallback_step(in);
    if (handing_over_) return tracked;
  }
  sent_command_ = out.command;
  return out;
}

}  // namespace fhdrl
