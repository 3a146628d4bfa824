#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/nav_env.hpp>
#include <fhdrl/sim/start_pose.hpp>

#include <algorithm>
#include <cassert>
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

std::string outcome_name(EpisodeOutcome outcome) {
  switch (outcome) {
    case EpisodeOutcome::Running: return "running";
    case EpisodeOutcome::Goal: return "goal";
    case EpisodeOutcome::Collision: return "collision";
    case EpisodeOutcome::Timeout: return "timeout";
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

void fill_rect(OccupancyGrid& grid, const Vec2& lo, const Vec2& hi) {
  const GridGeometry& g = grid.geometry;
  const Cell a = g.cell_of(lo);
  const Cell b = g.cell_of(hi);
  for (int y = std::max(0, a.y); y <= std::min(g.height - 1, b.y); ++y)
    for (int x = std::max(0, a.x); x <= std::min(g.width - 1, b.x); ++x) grid.at({x, y}) = OccupancyGrid::kOccupied;
}

}  // namespace

std::uint64_t training_episode_seed(std::uint64_t seed, std::uint64_t episode) {
  return mix(mix(seed) ^ mix(2 * episode)) & ~std::uint64_t{1};
}

std::uint64_t evaluation_episode_seed(std::uint64_t seed, std::uint64_t episode) {
  return mix(mix(seed) ^ mix(2 * episode + 1)) | std::uint64_t{1};
}

std::uint64_t selection_evaluation_seed(std::uint64_t seed) { return mix(seed ^ 0x5E1EC7ull); }

OccupancyGrid make_arena(const NavEnvConfig& c, Rng& rng) {
  GridGeometry g;
  g.resolution = c.resolution;
  g.width = g.height = static_cast<int>(std::lround(c.arena_size / c.resolution)) + 2;
  g.origin = Vec2(-c.resolution, -c.resolution);  // the inside of the walls spans [0, arena_size]^2
  OccupancyGrid grid(g, OccupancyGrid::kFree);
  for (int i = 0; i < g.width; ++i) {
    grid.at({i, 0}) = grid.at({i, g.height - 1}) = OccupancyGrid::kOccupied;
    grid.at({0, i}) = grid.at({g.width - 1, i}) = OccupancyGrid::kOccupied;
  }
  const double s = c.arena_size;
  const int boxes = c.min_boxes + static_cast<int>(rng.uniform_int(static_cast<std::uint64_t>(c.max_boxes - c.min_boxes + 1)));
  for (int i = 0; i < boxes; ++i) {
    const double w = rng.uniform(c.box_min, c.box_max);
    const double h = rng.uniform(c.box_min, c.box_max);
    const Vec2 centre(rng.uniform(0.0, s), rng.uniform(0.0, s));
    fill_rect(grid, centre - Vec2(w / 2, h / 2), centre + Vec2(w / 2, h / 2));
  }
  const int walls = static_cast<int>(rng.uniform_int(static_cast<std::uint64_t>(c.max_walls + 1)));
  for (int i = 0; i < walls; ++i) {
    const double length = rng.uniform(c.wall_min, c.wall_max);
    const bool horizontal = rng.uniform() < 0.5;
    const Vec2 start(rng.uniform(0.0, s), rng.uniform(0.0, s));
    const Vec2 extent = horizontal ? Vec2(length, 0.1) : Vec2(0.1, length);
    fill_rect(grid, start, start + extent);
  }
  return grid;
}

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

bool NavEnv::draw_start_and_goal(Rng& rng) {
  const double radius = config_.sim.robot.circumscribed_radius() + config_.start_clearance;
  footprint_free_mask(world_, radius, true, free_mask_);
  const GridGeometry& g = world_.geometry;
  std::size_t free_count = 0;
  for (const auto m : free_mask_) free_count += m;
  if (free_count == 0) return false;
  for (int attempt = 0; attempt < 20; ++attempt) {
    // The k-th free cell, uniform over free cells.
    std::size_t k = static_cast<std::size_t>(rng.uniform_int(free_count));
    std::size_t start_index = 0;
    for (std::size_t i = 0; i < free_mask_.size(); ++i)
      if (free_mask_[i] && k-- == 0) {
        start_index = i;
        break;
      }
    // Goals must be reachable: the start's 4-connected region of footprint-free cells.
    component_.clear();
    stack_.assign(1, start_index);
    std::vector<std::uint8_t>& seen = free_mask_;  // cells of the region are marked 2
    seen[start_index] = 2;
    while (!stack_.empty()) {
      const std::size_t i = stack_.back();
      stack_.pop_back();
      component_.push_back(static_cast<int>(i));
      const Cell c = g.cell(i);
      const Cell next[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
      for (const Cell n : next) {
        if (!g.contains(n)) continue;
        const std::size_t j = g.index(n);
        if (seen[j] == 1) {
          seen[j] = 2;
          stack_.push_back(j);
        }
      }
    }
    const Vec2 start = g.center(g.cell(start_index));
    for (int tries = 0; tries < 100; ++tries) {
      const auto j = static_cast<std::size_t>(component_[rng.uniform_int(component_.size())]);
      const Vec2 goal = g.center(g.cell(j));
      const double d = (goal - start).norm();
      if (d < config_.goal_min || d > goal_max_) continue;
      start_ = Pose2{start.x(), start.y(), rng.uniform(-M_PI, M_PI)};
      goal_ = goal;
      return true;
    }
    for (auto& m : free_mask_) m = m ? 1 : 0;  // unmark the region and try another start
  }
  return false;
}

const float* NavEnv::reset(std::uint64_t episode_seed) {
  Rng rng(episode_seed);
  for (int attempt = 0;; ++attempt) {
    const bool use_map = !config_.maps.empty() && rng.uniform() < config_.map_probability;
    if (use_map)
      world_ = config_.maps[rng.uniform_int(config_.maps.size())];
    else
      world_ = make_arena(config_, rng);
    if (!draw_start_and_goal(rng)) {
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
