#pragma once
/// The TD3 training environment: point-goal navigation of the simulated waffle_pi among static
/// boxes and dynamic obstacles, one action per lidar scan (0.2 s), observations from the shared
/// PolicyObservation builder. Deterministic: the same config and episode seed give the same episode.
#include <fhdrl/control/policy_observation.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/learning/arena.hpp>
#include <fhdrl/learning/reward.hpp>
#include <fhdrl/sim/sim_config.hpp>
#include <fhdrl/sim/simulation.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace fhdrl {

struct NavEnvConfig {
  // Arena: a walled square room with random boxes and wall segments drawn from the episode seed.
  double arena_size = 8.0;       ///< metres, side of the square room (inside the walls)
  double resolution = 0.05;      ///< metres per cell
  int min_boxes = 2;
  int max_boxes = 6;
  double box_min = 0.3;          ///< metres, box side
  double box_max = 1.2;
  int max_walls = 2;             ///< thin interior walls, 0..max_walls per arena
  double wall_min = 1.0;         ///< metres, wall length
  double wall_max = 3.0;
  /// Occupancy maps (e.g. data/maps/scenario*.yaml, already loaded) used instead of a random arena
  /// with probability map_probability.
  std::vector<OccupancyGrid> maps;
  double map_probability = 0.0;

  double goal_min = 1.0;         ///< metres, straight-line start-goal distance
  double goal_max = 5.0;
  double goal_tolerance = 0.3;   ///< metres: success when the goal distance drops below it
  double collision_range = 0.22; ///< metres, T_c: a lidar return closer than this is a collision
  double start_clearance = 0.15; ///< metres beyond the circumscribed radius for starts and goals
  double action_period = 0.2;    ///< seconds per action (one 5 Hz scan)
  double episode_time = 60.0;    ///< seconds of sim time before a timeout

  SimConfig sim;                 ///< robot, lidar; sim.obstacles.count is the dynamic obstacle count
  PolicyObservationConfig observation;
  RewardConfig reward;

  NavEnvConfig();
  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

enum class EpisodeOutcome { Running, Goal, Collision, Timeout };
std::string outcome_name(EpisodeOutcome outcome);

struct NavStep {
  const float* obs = nullptr;  ///< obs_dim floats, valid until the next reset()/step()
  double reward = 0.0;
  bool terminal = false;       ///< goal or collision: no bootstrap
  bool truncated = false;      ///< timeout: the episode ends but the state is not terminal
  EpisodeOutcome outcome = EpisodeOutcome::Running;
};

/// Seeds of training episodes (even) and evaluation episodes (odd) never coincide.
std::uint64_t training_episode_seed(std::uint64_t seed, std::uint64_t episode);
std::uint64_t evaluation_episode_seed(std::uint64_t seed, std::uint64_t episode);
/// The evaluation stream a training run of `seed` picks its best checkpoint on: another stream
/// than evaluation_episode_seed(seed, ·), which `fhdrl_train --eval` reports by default.
std::uint64_t selection_evaluation_seed(std::uint64_t seed);

class NavEnv {
 public:
  /// Throws ParameterError for an invalid config.
  explicit NavEnv(NavEnvConfig config);
  ~NavEnv();
  NavEnv(const NavEnv&) = delete;
  NavEnv& operator=(const NavEnv&) = delete;

  /// Starts an episode: arena, start, goal and obstacles drawn from episode_seed. Returns the
  /// first observation (valid until the next call).
  const float* reset(std::uint64_t episode_seed);
  /// Applies a policy action (2 values in [-1, 1]) for one action period. Requires an episode
  /// that has not ended.
  NavStep step(const float* action);

  int obs_dim() const { return observation_.obs_dim(); }
  const NavEnvConfig& config() const { return config_; }
  const PolicyObservation& observation() const { return observation_; }
  const Simulation& simulation() const { return *sim_; }
  const OccupancyGrid& world() const { return world_; }
  Vec2 goal() const { return goal_; }            ///< map frame, metres
  Pose2 start() const { return start_; }         ///< map frame
  double goal_distance() const;                  ///< metres, now
  double elapsed() const;                        ///< seconds of sim time in this episode
  int steps() const { return steps_; }
  /// Curriculum hook: the largest start-goal distance of the next episodes, metres, clamped to
  /// [goal_min, config goal_max].
  void set_goal_max(double metres);
  double goal_max() const { return goal_max_; }

 private:
  double approach(const LaserScan& scan, double yaw);  // after obs_ holds this step's observation

  NavEnvConfig config_;
  PolicyObservation observation_;
  OccupancyGrid world_;
  std::unique_ptr<Simulation> sim_;
  StartGoalSampler sampler_;
  std::vector<float> obs_;
  Pose2 start_;
  Vec2 goal_{0.0, 0.0};
  Twist previous_command_;
  SectorClosing closing_;        // approach cost: per-sector closing of the lidar, metres per action
  std::vector<float> closing_m_;
  double initial_distance_ = 0.0;
  double previous_distance_ = 0.0;
  int steps_ = 0;
  double goal_max_ = 5.0;
  int substeps_ = 20;
  bool ended_ = true;
};

}  // namespace fhdrl
