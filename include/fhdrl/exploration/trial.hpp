#pragma once
/// One autonomous exploration trial: sense -> map -> detect -> select -> plan -> control, in
/// simulated time, until no reachable frontier is left or the time limit ends it.
#include <fhdrl/control/controller.hpp>
#include <fhdrl/core/costmap.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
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
};

/// Why a trial ended (or that it has not yet).
enum class EndReason {
  Running,      ///< not ended yet
  NoFrontiers,  ///< no reachable frontier remained: exploration completed
  TimeLimit,    ///< loop.time_limit_s of simulated time ran out
};

/// "running", "no_frontiers", "time_limit": the names summary.json and trials.csv carry.
const char* to_string(EndReason reason);

struct TrialResult {
  bool completed = false;        ///< ended because no reachable frontier remained
  EndReason end_reason = EndReason::Running;
  double time_s = 0.0;           ///< simulated seconds until the end
  double distance_m = 0.0;       ///< ground-truth path length, metres
  double exploration_rate = 0.0; ///< percent, 0..100
  int collisions = 0;            ///< contact episodes (static + dynamic)
  int goals = 0;                 ///< goals issued
  int blacklisted = 0;           ///< goals given up on (unreachable or stalled; never preempted ones)
  int recoveries = 0;            ///< recovery sequences run
  int replans = 0;               ///< global plans computed
  int selections = 0;            ///< frontier detections + selections run
  double explorable_area_m2 = 0.0;
  std::vector<TimelineSample> timeline;  ///< 1 Hz
  Path trajectory;                       ///< ground-truth positions, map frame
  std::vector<Vec2> goal_points;         ///< every goal issued, map frame
  std::vector<Vec2> blacklist_points;    ///< every goal given up on, map frame
  std::vector<CollisionEvent> collision_events;  ///< one per counted collision, in order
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
  double distance() const;                    ///< ground-truth path length so far, metres
  double exploration_rate() const;            ///< percent
  const OccupancyGrid& ground_truth() const;
  const OccupancyGrid& explored() const;      ///< the robot's own map
  const Costmap& costmap() const;             ///< inflated from the robot's own map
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
