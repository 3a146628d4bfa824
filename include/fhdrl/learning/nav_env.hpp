#pragma once
/// The TD3 training environment: point-goal navigation of the simulated waffle_pi among static
/// boxes and dynamic obstacles, one action per lidar scan (0.2 s), observations from the shared
/// PolicyObservation builder. Deterministic: the same config and episode seed give the same episode.
#include <fhdrl/control/policy_observation.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/sim/sim_config.hpp>
#include <fhdrl/sim/simulation.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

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

/// A walled arena of the config drawn from rng (cells of config.resolution, origin (0, 0)).
OccupancyGrid make_arena(const NavEnvConfig& config, Rng& rng);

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
  bool draw_start_and_goal(Rng& rng);
  double approach(const LaserScan& scan, double yaw);  // after obs_ holds this step's observation

  NavEnvConfig config_;
  PolicyObservation observation_;
  OccupancyGrid world_;
  std::unique_ptr<Simulation> sim_;
  std::vector<std::uint8_t> free_mask_;
  std::vector<int> component_;
  std::vector<std::size_t> stack_;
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
