#pragma once
/// One autonomous exploration trial: sense -> map -> detect -> select -> plan -> control, in
/// simulated time, until no reachable frontier is left or the time limit ends it.
#include <fhdrl/control/controller.hpp>
#include <fhdrl/core/costmap.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/exploration/explorable_area.hpp>
#include <fhdrl/exploration/exploration_config.hpp>
#include <fhdrl/frontier/frontier.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fhdrl {

struct TimelineSample {
  double t_s = 0.0;               ///< simulated seconds
  double distance_m = 0.0;        ///< travelled so far, metres
  double exploration_rate = 0.0;  ///< percent of the explorable area known free
};

/// The start of one contact episode between the robot and the world.
struct CollisionEvent {
  double t_s = 0.0;      ///< simulated seconds
  Pose2 pose;            ///< robot, ground truth, map frame
  bool dynamic = false;  ///< with a moving obstacle (else a wall or static obstacle)
  /// m/s: the robot's own velocity along the line to the nearest moving obstacle's centre at the
  /// contact (positive: driving into it; a robot that stood still or backed away reads <= 0).
  /// Static contacts: the robot's forward speed.
  double robot_speed_toward = 0.0;
};

/// Why a trial ended (or that it has not yet). Whether it ended *completed* is TrialResult::completed.
enum class EndReason {
  Running,               ///< not ended yet
  NoFrontiers,           ///< no frontier was left on the robot's map
  UnreachableFrontiers,  ///< frontiers were left, but none with a path on the robot's costmap
  GoalsExhausted,        ///< reachable frontiers were left, and every one had been given up on (or refused)
  /// frontiers were left, and every one with a path had been visited: the robot reached its goal
  /// and the frontier stayed (GivenUpUnobservable: its unknown side cannot be seen from where the
  /// robot can go, e.g. the far wall of a slot narrower than the robot, which rays only graze)
  UnobservableFrontiers,
  TimeLimit,             ///< loop.time_limit_s of simulated time ran out
};

/// "running", "no_frontiers", "unreachable_frontiers", "goals_exhausted", "unobservable_frontiers",
/// "time_limit": the names summary.json and trials.csv carry.
const char* to_string(EndReason reason);

/// Why a frontier that was left at the end was not explored.
enum class FrontierFate {
  NotChosen,                ///< reachable and not given up on: the selector did not choose it (yet)
  NoPath,                   ///< no goal cell with a path on the robot's costmap
  BlockedByMovingObstacle,  ///< no path, but one exists once the cells that moving obstacles left
                            ///< occupied (occupied on the robot's map, free in the world) are cleared
  GivenUpNoPath,            ///< given up on: the planner found no path to it
  GivenUpStalled,           ///< given up on: no progress toward it, recoveries spent
  GivenUpUnobservable,      ///< given up on: reached, yet it did not go away
  DelayedByMovingObstacle,  ///< given up while something moving was on the map: a candidate again later
  BelowMinimumSize,         ///< shorter than frontier.min_size_m: never a candidate
  WallInterior,             ///< mostly along walls (frontier.max_wall_contact_fraction): never a candidate
};

/// "not_chosen", "no_path", "blocked_by_moving_obstacle", "given_up_no_path", "given_up_stalled",
/// "given_up_unobservable", "delayed_by_moving_obstacle", "below_minimum_size", "wall_interior".
const char* to_string(FrontierFate fate);

/// A frontier on the robot's map when the trial ended (map frame, metres).
struct RemainingFrontier {
  Vec2 centroid{0.0, 0.0};
  std::optional<Vec2> goal;  ///< its goal point, when it has one
  double length_m = 0.0;
  int cells = 0;
  FrontierFate fate = FrontierFate::NotChosen;
};

/// A goal given up on, and why.
struct GiveUpEvent {
  double t_s = 0.0;
  Vec2 goal{0.0, 0.0};          ///< map frame
  Vec2 robot{0.0, 0.0};         ///< where the robot was, map frame
  FrontierFate reason = FrontierFate::GivenUpStalled;  ///< one of the GivenUp* fates
  /// Something moving was on the robot's map: the goal is delayed (a candidate again after
  /// loop.moving_obstacle_delay_s), not struck.
  bool delayed = false;
};

/// A recovery sequence (wait, back up, spin) the loop ran.
struct RecoveryEvent {
  double t_s = 0.0;
  Vec2 robot{0.0, 0.0};      ///< map frame: where the robot stalled
  bool start_blocked = false; ///< the planner found the robot inside an obstacle's band (else: no progress)
  /// Began where the last one began: the last resort it went straight to ("escape" the first time,
  /// "retrace" after; loop.escape_repeated_stall), else empty.
  std::string straight_to;
};

/// The drive back to the start pose after exploration (loop.return_to_start).
struct ReturnResult {
  bool attempted = false;
  bool reached = false;       ///< within controller.goal_tolerance of the start and facing its yaw
  double time_s = 0.0;        ///< simulated seconds of the return alone
  double distance_m = 0.0;    ///< metres of the return alone
};

/// The robot's map against the ground truth, when exploration ended: of the cells its map calls
/// free or occupied (and the ground truth knows), the share that the ground truth calls the same.
struct MapAccuracy {
  long long known_cells = 0;       ///< cells the robot's map calls free or occupied
  long long compared_cells = 0;    ///< of those, the ones the ground truth knows (free or occupied)
  long long agreeing_cells = 0;    ///< of those, the ones whose state agrees
  double agreement_pct = 0.0;      ///< 100 * agreeing / compared (0 when nothing was compared)
  double free_agreement_pct = 0.0;      ///< the same over the cells the robot's map calls free
  double occupied_agreement_pct = 0.0;  ///< the same over the cells the robot's map calls occupied
};

/// The robot's pose estimate against the ground truth, sampled every control period.
struct LocalizationStats {
  int samples = 0;
  double mean_xy_m = 0.0;    ///< mean position error, metres
  double max_xy_m = 0.0;
  double mean_yaw_rad = 0.0; ///< mean |yaw error|, radians
  double max_yaw_rad = 0.0;
};

/// Compares a robot's map with the ground truth (same geometry).
MapAccuracy map_accuracy(const OccupancyGrid& map, const OccupancyGrid& ground_truth);

struct TrialResult {
  /// Exploration is done: the run ended because no frontier the robot could reach and had not yet
  /// looked at from its goal was left on its own map (end_reason no_frontiers, unreachable_frontiers
  /// or unobservable_frontiers), and the ground truth agrees: at least loop.completion_min_rate
  /// percent of the explorable area is known free.
  bool completed = false;
  EndReason end_reason = EndReason::Running;
  double time_s = 0.0;           ///< simulated seconds until exploration ended (the return is apart)
  double distance_m = 0.0;       ///< ground-truth path length until exploration ended, metres
  double exploration_rate = 0.0; ///< percent, 0..100
  int collisions = 0;            ///< contact episodes (static + dynamic), the return included
  int goals = 0;                 ///< goals issued
  int blacklisted = 0;           ///< goals given up on (unreachable or stalled; never preempted ones)
  int recoveries = 0;            ///< recovery sequences run
  int replans = 0;               ///< global plans computed
  int selections = 0;            ///< frontier detections + selections run
  double explorable_area_m2 = 0.0;
  double time_limit_s = 0.0;     ///< the limit this run had (loop.time_limit_s, grown with the area)
  std::vector<TimelineSample> timeline;  ///< 1 Hz
  Path trajectory;                       ///< ground-truth positions, map frame
  std::vector<Vec2> goal_points;         ///< every goal issued, map frame
  std::vector<Vec2> blacklist_points;    ///< every goal given up on, map frame
  std::vector<CollisionEvent> collision_events;  ///< one per counted collision, in order
  // Why it ended.
  std::string end_explanation;  ///< one sentence: why it ended, and the ground-truth check of "completed"
  std::vector<RemainingFrontier> remaining_frontiers;  ///< every frontier on the robot's final map
  std::vector<GiveUpEvent> give_ups;                   ///< in order
  std::vector<RecoveryEvent> recovery_events;          ///< in order
  /// Where the explorable area not known free lay when exploration ended: its 8-connected patches,
  /// largest first (ExplorableArea::missed_patches).
  std::vector<MissedPatch> missed_patches;
  ReturnResult return_home;
  long long moving_marks_taken_back = 0;  ///< map cells set back after a moving obstacle left (MovedObstacleEraser)
  double moving_obstacle_wait_s = 0.0;    ///< seconds the loop waited to end while marks of moving obstacles were on the map
  int shield_interventions = 0;           ///< control periods in which the loop's DynamicShield replaced the command
  int stopping_guard_interventions = 0;   ///< control periods in which the stopping guard braked instead (loop.stopping_guard)
  int make_room_moves = 0;                ///< control periods in which the robot drove away from a blob against it (loop.make_room)
  MapAccuracy map_accuracy;           ///< when exploration ended
  LocalizationStats localization;     ///< until exploration ended
};

class ExplorationTrial {
 public:
  /// Sets up the world and the robot. `controller` follows the global plan (the classical one when
  /// null); `selector` chooses the goals (make_selector(config.selector) when null: a caller's own
  /// selector, e.g. a learned one, sees the same candidates — reachable, not blacklisted — as a
  /// built-in one). Throws ParameterError for a bad config or a start pose in or too close to a wall.
  ExplorationTrial(const OccupancyGrid& ground_truth, const ExplorationConfig& config, const Pose2& start,
                   std::uint64_t seed, std::unique_ptr<Controller> controller = nullptr,
                   std::unique_ptr<FrontierSelector> selector = nullptr);
  ~ExplorationTrial();
  ExplorationTrial(const ExplorationTrial&) = delete;
  ExplorationTrial& operator=(const ExplorationTrial&) = delete;

  /// Advances one control period (1/control_hz simulated seconds). Returns false once finished.
  bool tick();
  /// Runs to the end; `on_tick` (may be empty) is called after every tick.
  const TrialResult& run(const std::function<void(const ExplorationTrial&)>& on_tick = {});
  bool finished() const;

  /// Metrics so far (final once finished()).
  const TrialResult& result() const;
  double time() const;                        ///< simulated seconds
  Pose2 pose() const;                         ///< ground truth, map frame
  Pose2 estimated_pose() const;               ///< what the robot believes, map frame
  double distance() const;                    ///< ground-truth path length so far, metres
  double exploration_rate() const;            ///< percent
  const OccupancyGrid& ground_truth() const;
  const OccupancyGrid& explored() const;      ///< the robot's own map
  const Costmap& costmap() const;             ///< inflated from the robot's own map
  /// What the exploration rate counts (cells, row-major over the ground truth: 1 where explorable).
  const std::vector<std::uint8_t>& explorable_mask() const;
  const std::vector<Frontier>& frontiers() const;  ///< of the last detection
  std::optional<Vec2> goal() const;           ///< current goal point, map frame
  const Path& plan() const;                   ///< current global plan, map frame
  std::vector<Pose2> dynamic_obstacles() const;
  const ExplorationConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A start pose for a map drawn from the seed: a free pose with footprint clearance in the largest
/// reachable free region (map frame). Throws Error when the map has none.
Pose2 default_start_pose(const OccupancyGrid& ground_truth, const ExplorationConfig& config, std::uint64_t seed);

}  // namespace fhdrl
