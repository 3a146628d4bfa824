#pragma once
/// The TD3 policy as a local controller: the trained actor drives towards a look-ahead point of the
/// global path (or the path's end, the frontier goal itself as in the paper), acting once per lidar
/// scan period and holding its command in between, behind a lidar dynamic-obstacle shield and a
/// costmap safety filter.
#include <fhdrl/control/collision_checker.hpp>
#include <fhdrl/control/controller.hpp>
#include <fhdrl/control/dynamic_shield.hpp>
#include <fhdrl/control/policy_observation.hpp>
#include <fhdrl/nn/mlp.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fhdrl {

/// Metres the TD3 safety filter's disc exceeds the robot's footprint radius (see collision below).
inline constexpr double kTd3SafetyRadiusMargin = 0.01;

/// The TD3 controller's dynamic shield: DynamicShieldConfig's defaults, but it may back the robot
/// away from an obstacle that comes at it (two reverse speeds, down to the waffle_pi's top speed
/// 0.26 m/s), which the policy itself never does. Over the moving-obstacles acceptance's 60
/// `nf-td3` trials that took the contacts with moving obstacles from 0.73 to 0.57 per 100 s.
inline DynamicShieldConfig td3_dynamic_shield_defaults() {
  DynamicShieldConfig c;
  c.reverse_steps = 2;
  c.max_reverse_v = 0.26;
  return c;
}

struct Td3ControllerConfig {
  enum class GoalMode {
    Carrot,    ///< a point `lookahead` metres further along the A* path (default)
    Frontier,  ///< the path's last point, the frontier goal, as in the paper
  };
  PolicyObservationConfig observation;  ///< must match the weights' metadata
  GoalMode goal_mode = GoalMode::Carrot;
  double lookahead = 1.2;         ///< metres along the path, Carrot mode
  /// Carrot mode with a costmap: the carrot is pulled back along the path (in 0.1 m steps, down to
  /// min_lookahead) until the straight segment robot -> carrot stays out of inscribed and lethal
  /// cells. The policy steers straight at its goal, so a carrot behind a wall corner makes it cut
  /// the corner; a visible carrot keeps it on the planned side.
  bool visible_carrot = true;
  double min_lookahead = 0.5;     ///< metres
  double goal_tolerance = 0.25;   ///< metres from the path end for GoalReached
  /// Rotate in place (v = 0) instead of asking the policy when the goal bearing exceeds this,
  /// radians (0 disables), if the circumscribed disc is clear of the costmap's inscribed band. The policy never reverses, so at a sharp turn of the path it swings wide
  /// and can overshoot a side passage; the planner then reroutes it round a loop of the maze.
  double rotate_to_heading_angle = 0.9;
  double rotate_to_heading_omega = 1.5;  ///< rad/s, the largest in-place turn rate
  double action_period = 0.2;     ///< seconds: one action per 5 Hz scan, as in training
  /// Reject a command whose arc, driven for safety_horizon_s (at most safety_distance metres),
  /// enters an inscribed or lethal costmap cell or brings the box within collision.contact_margin of
  /// a lethal cell, turns on the spot included (CollisionChecker::trajectory_collides); send the
  /// rotation alone instead where the circumscribed disc is clear and the turn passes the same
  /// check, else stop.
  bool safety_filter = true;
  double safety_horizon_s = 0.6;  ///< seconds
  double safety_distance = 0.25;  ///< metres
  /// The disc the safety filter checks: kTd3SafetyRadiusMargin beyond the robot's 0.21 m footprint
  /// radius (RobotDescription::footprint_radius), because the
  /// robot's mapped wall can sit a cell off the true one. Over the 30 fh-td3 trials of the paper
  /// benchmark: 0.21 -> up to 2 contacts per trial (wall ends), 0.23 -> two trials stalled before
  /// narrow passages (80 and 96 % explored), 0.22 -> all >= 99 % and 0.1 contacts per trial.
  CollisionCheckConfig collision{0.21 + kTd3SafetyRadiusMargin, false};
  /// Moving obstacles tracked from the lidar: a command that would meet one within the horizon is
  /// replaced by the grid command whose first predicted contact comes latest (DynamicShield). It
  /// acts before the costmap safety filter and never where no moving obstacle is predicted.
  DynamicShieldConfig dynamic_shield = td3_dynamic_shield_defaults();
  /// Where for handover_after_s seconds no command that drives got out (the safety filter kept
  /// refusing the policy, or the policy stood, perhaps turning on the spot, where walls are close;
  /// turning to face the goal and waiting for a moving obstacle do not count), the
  /// fallback tracker (set_fallback: the classical controller, when the factory builds this one)
  /// drives along the same path for handover_distance metres of travel, then the policy resumes.
  /// The policy steers to a few centimetres; a door 0.50 m wide leaves the filter's disc 3 cm a
  /// side, so it stalls there, where path tracking passes. 0 turns the handover off.
  double handover_after_s = 1.0;
  double handover_distance = 1.0;  ///< metres

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// "carrot" | "frontier"; throws ParameterError(field) for another name.
Td3ControllerConfig::GoalMode parse_goal_mode(const std::string& name, const std::string& field);

/// "carrot" or "frontier", the name parse_goal_mode() reads.
const char* to_string(Td3ControllerConfig::GoalMode mode);

class Td3Controller : public Controller {
 public:
  /// Takes a loaded actor and its file's metadata (`source` names the file in errors). Throws
  /// FormatError when the metadata or the actor's sizes do not match config.observation
  /// (input obs_dim(), output 2), ParameterError for a bad config.
  Td3Controller(Mlp actor, const std::map<std::string, std::string>& metadata, const Td3ControllerConfig& config,
                const std::string& source);

  /// Loads the actor with load_mlp_with_metadata; throws FileError / FormatError naming the file.
  static std::unique_ptr<Td3Controller> from_file(const std::string& path, const Td3ControllerConfig& config = {});

  std::string name() const override { return "td3_policy"; }
  bool shields_itself() const override { return config_.dynamic_shield.enabled; }
  /// Path in the map frame, metres; the last point is the goal.
  void set_path(const Path& path) override;
  /// One control step; command in the robot frame (m/s, rad/s). Needs in.scan (Blocked without).
  ControlOutput compute(const ControlInput& in) override;
  void reset() override;
  /// The tracker that drives where the filter keeps refusing the policy (see handover_after_s);
  /// none by default. It gets every path this controller gets.
  void set_fallback(std::unique_ptr<Controller> fallback);
  /// The goal the policy steers at now (map frame, metres): carrot or path end per goal_mode.
  Vec2 choose_goal(const Vec2& robot, const Costmap* costmap);

  const Td3ControllerConfig& config() const { return config_; }
  /// The point the policy was last steered at, map frame, metres.
  Vec2 last_goal() const { return last_goal_; }
  /// The command the policy itself chose at its last action (before the safety filter), robot frame.
  Twist policy_command() const { return policy_command_; }
  /// The observation of the last action period (obs_dim floats; see PolicyObservation).
  const std::vector<float>& last_observation() const { return obs_; }
  /// Actions the policy took since reset(); the filter's interventions since reset().
  std::int64_t actions() const { return actions_; }
  std::int64_t interventions() const { return interventions_; }
  /// Actions that rotated in place instead of querying the policy since reset().
  std::int64_t rotations() const { return rotations_; }
  /// Actions the dynamic-obstacle shield replaced since reset().
  std::int64_t shield_interventions() const { return shield_interventions_; }
  /// Times the fallback tracker took over since reset(); whether it drives now.
  std::int64_t handovers() const { return handovers_; }
  bool handing_over() const { return handing_over_; }
  const DynamicShield& dynamic_shield() const { return shield_; }

 private:
  Td3ControllerConfig config_;
  Mlp actor_;
  PolicyObservation observation_;
  CollisionChecker checker_;
  DynamicShield shield_;
  Path path_;
  std::size_t segment_ = 0;
  std::vector<float> obs_;
  float action_[2] = {0.0f, 0.0f};
  std::int64_t last_bucket_ = -1;
  Twist policy_command_;
  Twist action_command_;  // the command of this action period: the policy's, or the shield's
  Twist sent_command_;
  Vec2 last_goal_{0.0, 0.0};
  std::int64_t actions_ = 0;
  std::int64_t interventions_ = 0;
  std::int64_t rotations_ = 0;
  std::int64_t shield_interventions_ = 0;
  std::unique_ptr<Controller> fallback_;
  double stalled_since_ = -1.0;     // s, since when no command that drives got out; < 0: it drives
  bool turning_to_heading_ = false;  // the last action turns on the spot to face the goal
  bool shielded_ = false;            // the dynamic shield changed the last action
  bool handing_over_ = false;
  double handover_travel_ = 0.0;  // metres driven under the fallback in this handover
  Vec2 last_position_{0.0, 0.0};
  std::int64_t handovers_ = 0;

  ControlOutput fallback_step(const ControlInput& in);
  /// The action period `time` falls in: the policy acts once per period.
  std::int64_t action_bucket(double time) const;
};

}  // namespace fhdrl
