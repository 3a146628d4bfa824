#pragma once
/// Everything one exploration trial is configured by, with the defaults of `fhdrl_explore`.
#include <fhdrl/control/regulated_pure_pursuit.hpp>
#include <fhdrl/control/td3_controller.hpp>
#include <fhdrl/exploration/moved_obstacle_eraser.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>
#include <fhdrl/mapping/mapper.hpp>
#include <fhdrl/planning/astar.hpp>
#include <fhdrl/planning/inflation.hpp>
#include <fhdrl/scoring/heuristic_config.hpp>
#include <fhdrl/sim/sim_config.hpp>

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace fhdrl {

/// The least time limit a run gets by default (LoopConfig::time_limit_s = 0), simulated seconds.
inline constexpr double kDefaultTimeLimitS = 10800.0;

/// When and how the loop re-selects goals, gives up on them and ends.
struct LoopConfig {
  double control_hz = 20.0;          ///< controller rate, Hz (physics_hz must be a multiple)
  double map_update_period_s = 0.5;  ///< costmap refresh and path check period, seconds of sim time
  double reselect_period_s = 2.0;    ///< periodic frontier re-selection, seconds of sim time
  /// A new frontier preempts the current goal only when its h is lower by this fraction of |h|
  /// (and by at least hysteresis_abs); this is what stops two frontiers trading places.
  double hysteresis = 0.15;
  double hysteresis_abs = 0.02;
  double min_goal_time_s = 3.0;      ///< a goal is kept at least this long unless it is reached or vanishes
  /// A goal point left for a better one cannot preempt another goal for this long, seconds (it can
  /// still be chosen when the current goal ends). The default, forever, rules out any A-B-A cycle.
  double preemption_tabu_s = std::numeric_limits<double>::infinity();
  double goal_match_radius_m = 1.0;  ///< a frontier still "is" the goal when its goal point lies this close, metres
  double goal_moved_m = 0.3;         ///< replan when the goal point moves more than this, metres
  double replan_period_s = 5.0;      ///< replan periodically anyway, seconds
  double blacklist_radius_m = 0.6;   ///< frontiers whose goal or centroid lie this close to a blacklisted point are skipped
  double progress_distance_m = 0.1;  ///< progress = remaining path length shrinking by this much, metres
  double progress_timeout_s = 10.0;  ///< no progress for this long -> a recovery
  int max_recoveries = 2;            ///< recoveries per goal before it is blacklisted (the 30 s of explore_lite)
  /// Times a goal may be given up on; all but the last are lifted once no other frontier is left.
  int max_strikes = 2;
  double termination_confirm_s = 3.0; ///< "no reachable frontier" must hold this long before the run ends
  /// Simulated seconds; the run ends uncompleted after this. 0 (the default): from the map,
  /// max(kDefaultTimeLimitS, time_limit_per_m2_s × the explorable area in m²), so a large map is
  /// not cut off at 3 h (willow_full, 1357 m²: 7.5 h). A positive value is the limit exactly.
  double time_limit_s = 0.0;
  double time_limit_per_m2_s = 20.0;  ///< seconds per explorable m² of the default limit
  /// The ground-truth check on "completed", percent: a run that found no reachable frontier left is
  /// completed only if at least this much of the explorable area is known free. Below it the robot's
  /// map closed off space it never saw (a door too narrow for its costmap, marks of moving obstacles).
  double completion_min_rate = 95.0;
  /// After exploration ends (by anything but the time limit), drive back to the start pose; the
  /// return's time and distance are reported apart (TrialResult::return_home).
  bool return_to_start = false;
  /// Brake instead of sending a command whose stop (one control period of it, then braking at the
  /// robot's acceleration limits) would bring the box within the contact margin of a lethal cell
  /// (CollisionChecker::stopping_collides), whatever the controller or recovery behind it.
  bool stopping_guard = true;
  /// When a recovery's wait, back-up and spin leave the robot where it was (wedged), end it with an
  /// escape: the fewest short moves, found on the costmap, that get it further along its path (Escape).
  bool escape = true;
  /// With escape: a recovery that begins where the last one began (within 1 cm, estimated pose)
  /// goes straight to the escape. The wait, back-up and spin were tried there and left the robot
  /// where it was; a spin that turns it, after which the path follower turns it back to the same
  /// blocked arc, would otherwise count as moving it and hold the escape back for good.
  bool escape_repeated_stall = true;
  /// Where the escape finds no way: drive back along the track the robot came by, up to 1 m of it
  /// (Retrace): the way in was clear for the box. For a box that drove forward into a gap among
  /// specks and can neither turn there nor find a pose further along its plan.
  bool retrace = true;
  /// Moving obstacles: a goal given up while something moving blocks it is delayed, not struck.
  /// Blocked means: no path, but one once the marks of what moves (MovedObstacleEraser) are
  /// cleared; or no progress while such marks are on the map. A delayed goal is a candidate again
  /// after moving_obstacle_delay_s, and the loop waits for it rather than end. A run of delays (each
  /// give-up within two delay periods of the last delay's end) lasts at most
  /// moving_obstacle_patience_s; a give-up after that is struck as any other, unless the way is
  /// open but for the marks of a track seen moving (MovedObstacleEraser::moving_mark_cells):
  /// something that moves is in the way now, and the goal is delayed again however long it took.
  /// Making room: where something moves, a robot that stands or turns on the spot with a tracked
  /// blob within make_room_gap_m of its disc drives straight away from it at make_room_speed
  /// (where the costmap allows), so that an obstacle bouncing between it and a wall is let out.
  bool make_room = true;
  double make_room_gap_m = 0.08;
  double make_room_speed = 0.12;
  double moving_obstacle_delay_s = 10.0;
  double moving_obstacle_patience_s = 300.0;
  /// When no selectable frontier is left but one would be reachable without the marks of what
  /// moves (a corridor an obstacle stands in), the loop waits up to this long, seconds, before it ends.
  double moving_obstacle_wait_s = 30.0;
  double timeline_period_s = 1.0;    ///< timeline sampling period, seconds (1 Hz)
  double trajectory_spacing_m = 0.05;///< trajectory points at least this far apart, metres
  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

struct ExplorationConfig {
  SimConfig sim;
  std::string mapper = "logodds";  ///< "logodds" | "octomap"
  MapperConfig mapping;
  InflationConfig inflation;
  FrontierConfig frontier;
  std::string selector = "fh";     ///< see selector_names()
  HeuristicConfig heuristic;
  PlannerConfig planner;
  RppConfig controller;
  /// The policy controller (`--controller td3`); its observation comes from the weights file and
  /// its goal_tolerance from controller.goal_tolerance.
  Td3ControllerConfig td3;
  LoopConfig loop;
  /// Taking back the marks moving obstacles leave in the map (see MovedObstacleEraser).
  MovedObstacleEraserConfig moved_obstacles;
  /// The shield against moving obstacles the loop puts on every command it sends: the classical
  /// controller's, the recoveries', and the robot's standing still while it waits (a stopped robot
  /// is hit too). The TD3 controller's own (td3.dynamic_shield) filters its actions instead.
  /// Reverse speeds go down to controller.max_linear_vel.
  DynamicShieldConfig shield = [] {
    DynamicShieldConfig s;
    s.reverse_steps = 2;
    return s;
  }();

  /// Fills every number that restates the robot (sim.robot) from it: the costmap's inscribed
  /// radius, the controllers' collision discs, speed and acceleration limits, and the copies of the
  /// inflation the controller reads (inscribed radius, cost scaling factor) and td3.goal_tolerance.
  /// The defaults already agree; call it after changing the robot, before overriding a part.
  void derive_from_robot();
  /// Validates every member, then that the parts agree: throws ParameterError naming the field and
  /// the bad value, or both fields when two parts disagree (e.g. controller.inscribed_radius and
  /// inflation.inscribed_radius, or a controller limit above the robot's).
  void validate() const;
};

/// Every field of `config` as ("section.key", value as YAML text), in configs/default.yaml's order:
/// the keys load_exploration_config() reads.
std::vector<std::pair<std::string, std::string>> exploration_config_fields(const ExplorationConfig& config);

/// Reads a YAML file over `base`: every key present overrides the field of the same name
/// (sections sim, robot, lidar, odometry, localization, obstacles, mapping, inflation, frontier, heuristic,
/// planner, controller, td3_controller, loop; a nested struct is a nested mapping, e.g.
/// td3_controller.dynamic_shield.tracker). The robot section is applied first and
/// derive_from_robot() fills what it implies, so a file that only changes the robot stays
/// consistent. Unknown keys are errors (FormatError naming the file and key), so a typo never
/// silently falls back to a default; the result is validated (FormatError naming the file).
ExplorationConfig load_exploration_config(const std::string& yaml_path, const ExplorationConfig& base = {});

/// Only the keys of a YAML file over `base`, exactly as written: no derive_from_robot(), no copies
/// following their source, no validation (for tools that inspect or convert config files).
ExplorationConfig read_exploration_keys(const std::string& yaml_path, const ExplorationConfig& base = {});

}  // namespace fhdrl
