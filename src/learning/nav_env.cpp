#include <fhdrl/core/error.hpp>
#include <fhdrl/learning/nav_env.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace fhdrl {

std::string outcome_name(EpisodeOutcome outcome) {
  switch (outcome) {
    case EpisodeOutcome::Running: return "running";
    case EpisodeOutcome::Goal: return "goal";
    case EpisodeOutcome::Collision: return "collision";
    case EpisodeOutcome::Timeout: return "timeout";
  }
  return "?";
}

NavEnvConfig::NavEnvConfig() { sim.obstacles.count = 6; }

void NavEnvConfig::validate() const {
  require(std::isfinite(arena_size) && arena_size >= 2.0, "env.arena_size", ">= 2 metres", arena_size);
  require(std::isfinite(resolution) && resolution > 0.0 && resolution <= 0.2, "env.resolution", "in (0, 0.2] metres",
          resolution);
  require(min_boxes >= 0, "env.min_boxes", ">= 0", min_boxes);
  require(max_boxes >= min_boxes, "env.max_boxes", ">= min_boxes", max_boxes);
  require(box_min > 0.0 && box_max >= box_min, "env.box_max", ">= box_min > 0 metres", box_max);
  require(max_walls >= 0, "env.max_walls", ">= 0", max_walls);
  require(wall_min > 0.0 && wall_max >= wall_min, "env.wall_max", ">= wall_min > 0 metres", wall_max);
  require(map_probability >= 0.0 && map_probability <= 1.0, "env.map_probability", "in [0, 1]", map_probability);
  require(map_probability == 0.0 || !maps.empty(), "env.map_probability", "0 when no maps are given",
          map_probability);
  require(std::isfinite(goal_min) && goal_min > 0.0, "env.goal_min", "> 0 metres", goal_min);
  require(std::isfinite(goal_max) && goal_max >= goal_min, "env.goal_max", ">= goal_min", goal_max);
  require(std::isfinite(goal_tolerance) && goal_tolerance > 0.0, "env.goal_tolerance", "> 0 metres", goal_tolerance);
  require(std::isfinite(collision_range) && collision_range >= 0.0, "env.collision_range", ">= 0 metres",
          collision_range);
  require(std::isfinite(start_clearance) && start_clearance >= 0.0, "env.start_clearance", ">= 0 metres",
          start_clearance);
  require(std::isfinite(action_period) && action_period > 0.0, "env.action_period", "> 0 seconds", action_period);
  const double substeps = action_period * sim.physics_hz;
  require(std::abs(substeps - std::round(substeps)) < 1e-6, "env.action_period",
          "a multiple of 1/sim.physics_hz seconds", action_period);
  require(std::isfinite(episode_time) && episode_time >= action_period, "env.episode_time", ">= action_period",
          episode_time);
  sim.validate();
  observation.validate();
  reward.validate();
}

namespace {

std::uint64_t mix(std::uint64_t z) {  // splitmix64 finaliser
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t training_episode_seed(std::uint64_t seed, std::uint64_t episode) {
  return mix(mix(seed) ^ mix(2 * episode)) & ~std::uint64_t{1};
}

std::uint64_t evaluation_episode_seed(std::uint64_t seed, std::uint64_t episode) {
  return mix(mix(seed) ^ mix(2 * episode + 1)) | std::uint64_t{1};
}

std::uint64_t selection_evaluation_seed(std::uint64_t seed) { return mix(seed ^ 0x5E1EC7ull); }

NavEnv::NavEnv(NavEnvConfig config)
    : config_(std::move(config)),
      observation_(config_.observation),
      closing_(config_.observation.sectors, config_.observation.range_max) {
  config_.validate();
  goal_max_ = config_.goal_max;
  substeps_ = static_cast<int>(std::lround(config_.action_period * config_.sim.physics_hz));
  obs_.assign(static_cast<std::size_t>(observation_.obs_dim()), 0.0f);
}

NavEnv::~NavEnv() = default;

const float* NavEnv::reset(std::uint64_t episode_seed) {
  Rng rng(episode_seed);
  for (int attempt = 0;; ++attempt) {
    const bool use_map = !config_.maps.empty() && rng.uniform() < config_.map_probability;
    if (use_map)
      world_ = config_.maps[rng.uniform_int(config_.maps.size())];
    else
      world_ = make_arena(config_, rng);
    const double radius = config_.sim.robot.circumscribed_radius() + config_.start_clearance;
    if (!sampler_.draw(world_, radius, config_.goal_min, goal_max_, rng, start_, goal_)) {
      if (attempt > 50) throw Error("NavEnv: no start/goal pair found in 50 arenas; check env.goal_min/goal_max");
      continue;
    }
    try {
      sim_ = std::make_unique<Simulation>(world_, config_.sim, start_, rng.next_u64());
      break;
    } catch (const Error&) {
      // Obstacles could not be placed in this world: draw another one from the same stream.
      if (attempt > 50) throw;
    }
  }
  previous_command_ = {};
  initial_distance_ = previous_distance_ = goal_distance();
  steps_ = 0;
  ended_ = false;
  observation_.reset_history();
  closing_m_.resize(static_cast<std::size_t>(config_.observation.sectors));
  closing_.reset();
  closing_.update(sim_->last_scan(), sim_->pose().yaw, closing_m_.data());
  observation_.build(sim_->last_scan(), sim_->pose(), goal_, previous_command_, obs_.data());
  return obs_.data();
}

void NavEnv::set_goal_max(double metres) { goal_max_ = std::clamp(metres, config_.goal_min, config_.goal_max); }

double NavEnv::approach(const LaserScan& scan, double yaw) {
  closing_.update(scan, yaw, closing_m_.data());
  const RewardConfig& r = config_.reward;
  const int sectors = config_.observation.sectors;
  const float* pooled = obs_.data();  // this step's observation starts with the pooled sectors
  double worst = 0.0;
  for (int k = 0; k < sectors; ++k) {
    const double range = pooled[k] * config_.observation.range_max;
    const double closing = closing_m_[static_cast<std::size_t>(k)] / config_.action_period;
    const double nearness = std::max(0.0, 1.0 - range / r.approach_range);
    worst = std::max(worst, std::clamp(closing / r.approach_speed, 0.0, 1.0) * nearness);
  }
  return worst;
}

double NavEnv::goal_distance() const { return (goal_ - sim_->pose().position()).norm(); }

double NavEnv::elapsed() const { return sim_ ? sim_->time() : 0.0; }

NavStep NavEnv::step(const float* action) {
  assert(!ended_ && sim_);
  const Twist command = observation_.action_to_command(action);
  const int collisions_before = sim_->collisions();
  for (int i = 0; i < substeps_; ++i) sim_->step(command);
  ++steps_;
  const LaserScan& scan = sim_->last_scan();
  const Pose2 pose = sim_->pose();
  const double min_range = PolicyObservation::min_range(scan);
  const double distance = goal_distance();

  RewardInputs in;
  const Vec2 delta = goal_ - pose.position();
  in.goal_angle = wrap_angle(std::atan2(delta.y(), delta.x()) - pose.yaw);
  in.v = command.v;
  in.omega = command.omega;
  in.max_v = config_.observation.max_v;
  in.max_omega = config_.observation.max_omega;
  in.initial_distance = initial_distance_;
  in.previous_distance = previous_distance_;
  in.distance = distance;
  in.min_range = min_range;
  in.collision_range = config_.collision_range;
  previous_command_ = command;
  previous_distance_ = distance;
  observation_.build(scan, pose, goal_, previous_command_, obs_.data());
  in.approach = config_.reward.approach_cost > 0.0 ? approach(scan, pose.yaw) : 0.0;
  in.collided = sim_->collisions() > collisions_before || sim_->in_contact() || min_range < config_.collision_range;
  in.reached = !in.collided && distance < config_.goal_tolerance;

  NavStep out;
  out.reward = compute_reward(config_.reward, in);
  if (in.collided)
    out.outcome = EpisodeOutcome::Collision;
  else if (in.reached)
    out.outcome = EpisodeOutcome::Goal;
  else if (sim_->time() + 1e-9 >= config_.episode_time)
    out.outcome = EpisodeOutcome::Timeout;
  out.terminal = in.collided || in.reached;
  out.truncated = out.outcome == EpisodeOutcome::Timeout;
  ended_ = out.terminal || out.truncated;
  out.obs = obs_.data();
  return out;
}

}  // namespace fhdrl
