#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/csv.hpp>
#include <fhdrl/learning/td3_trainer.hpp>
#include <fhdrl/nn/mlp_io.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <sstream>

namespace fhdrl {

std::map<std::string, std::string> training_metadata(const Td3TrainingConfig& c, const std::string& command_line,
                                                     std::int64_t steps) {
  PolicyObservation observation(c.env.observation);
  auto m = observation.metadata(c.env.sim.lidar.beams);
  const RewardConfig& r = c.env.reward;
  std::ostringstream reward;
  switch (r.kind) {
    case RewardKind::Paper:
      reward << "paper Algorithm 2 x " << r.paper_scale << " (goal +5000, collision -2000, -50 below 1.5 T_c, T_c "
             << c.env.collision_range << " m)";
      break;
    case RewardKind::Progress:
      reward << "progress: " << r.progress_gain << "*(d_prev-d) - " << r.turn_cost << "*|omega|/max_omega - "
             << r.time_cost << " - " << r.proximity_cost << "*max(0," << r.proximity_range << "-min_range)/"
             << r.proximity_range;
      if (r.approach_cost > 0.0)
        reward << " - " << r.approach_cost << "*max_sector(clamp(closing/" << r.approach_speed << ",0,1)*max(0,1-range/"
               << r.approach_range << "))";
      reward << "; goal " << r.goal_reward << ", collision " << r.collision_penalty;
      break;
    case RewardKind::DrlNav:
      reward << "drl_nav: v/max_v/2 - |omega|/max_omega/2 - max(0,1-min_range)/2; goal " << r.drl_goal_reward
             << ", collision " << r.drl_collision_penalty;
      break;
  }
  m["fhdrl.reward"] = reward.str();
  m["fhdrl.env"] = "arena " + std::to_string(c.env.arena_size) + " m, dynamic obstacles " +
                   std::to_string(c.env.sim.obstacles.count) + ", goal " + std::to_string(c.env.goal_min) + ".." +
                   std::to_string(c.env.goal_max) + " m, tolerance " + std::to_string(c.env.goal_tolerance) +
                   " m, action period " + std::to_string(c.env.action_period) + " s";
  m["fhdrl.train.command"] = command_line;
  m["fhdrl.train.seed"] = std::to_string(c.seed);
  m["fhdrl.train.steps"] = std::to_string(steps);
  if (c.shield) m["fhdrl.train.shield"] = "dynamic obstacle shield (defaults) on every executed action";
  return m;
}

namespace {

std::string stem_of(const std::string& out_path) {
  std::filesystem::path p(out_path);
  return (p.parent_path() / p.stem()).string();
}

std::string fmt(double v) { return format_general(v, 6); }

// The n-th comma-separated field of a log row (the training logs hold no quoted fields).
std::string csv_field(const std::string& line, std::size_t n) {
  std::size_t begin = 0;
  for (std::size_t i = 0; i < n && begin != std::string::npos; ++i) begin = line.find(',', begin) + 1;
  if (begin == 0 && n > 0) return "";
  const std::size_t end = line.find(',', begin);
  return line.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

// The step column's value; a field that is not a whole number reads as past every step (dropped).
std::int64_t logged_step(const std::string& field) {
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(field.c_str(), &end, 10);
  if (field.empty() || errno == ERANGE || end != field.c_str() + field.size()) return INT64_MAX;
  return value;
}

// On resume: drops the rows of a training log whose step column is past the checkpoint's step
// (written after the checkpoint by a run that was then killed), so the log continues exactly.
void drop_rows_after(const std::string& path, std::size_t step_column, std::int64_t step) {
  if (!std::filesystem::exists(path)) return;
  std::string text = read_file(path);
  text.erase(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);  // a row cut short by a kill
  std::istringstream in(text);
  std::string kept, line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (!header && logged_step(csv_field(line, step_column)) > step) continue;
    header = false;
    kept += line + "\n";
  }
  write_file_atomically(path, kept);
}

Td3TrainingConfig prepared(Td3TrainingConfig config) {
  config.td3.obs_dim = config.env.observation.obs_dim();
  load_env_maps(config.env, config.map_paths);
  config.validate();
  return config;
}

const TrainingOutputs& checked(const TrainingOutputs& outputs) {
  require(!outputs.out_path.empty(), "--out", "a weights path", 0);
  if (const auto parent = std::filesystem::path(outputs.out_path).parent_path(); !parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec || !std::filesystem::is_directory(parent))
      throw FileError(outputs.out_path, "cannot create the folder " + parent.string() + " for the trained actor" +
                                            (ec ? ": " + ec.message() : std::string()));
  }
  return outputs;
}

NavEnvConfig eval_env_config(const Td3TrainingConfig& config) {
  NavEnvConfig c = config.env;
  if (config.eval_dynamic_obstacles >= 0) c.sim.obstacles.count = config.eval_dynamic_obstacles;
  return c;
}

}  // namespace

Td3Trainer::Td3Trainer(Td3TrainingConfig config, TrainingOutputs outputs, std::ostream& log)
    : config_(prepared(std::move(config))),
      outputs_(checked(outputs)),
      log_(log),
      stem_(stem_of(outputs_.out_path)),
      checkpoint_dir_(stem_ + "_checkpoint"),
      best_path_(stem_ + "_best.safetensors"),
      init_rng_(Rng::derive(config_.seed, 1)),
      td3_(config_.td3, init_rng_),
      env_(config_.env),
      eval_env_(eval_env_config(config_)),
      // Checkpoints are picked on this stream; `fhdrl_train --eval` defaults to the stream of the
      // run's seed itself, so the figures reported for a shipped checkpoint never come from the
      // episodes that chose it.
      eval_seed_(selection_evaluation_seed(config_.seed)),
      obs_(static_cast<std::size_t>(config_.td3.obs_dim)) {
  if (!outputs_.resume_dir.empty()) resume();
  // Reseeded from the step so a resumed run draws fresh (not repeated) noise.
  rng_ = Rng::derive(config_.seed, 1000 + static_cast<std::uint64_t>(state_.step));
  open_logs(!outputs_.resume_dir.empty());
  if (config_.shield) {
    const CommandLimits limits = command_limits(config_.env.observation);
    shield_ = std::make_unique<DynamicShield>(DynamicShieldConfig{}, limits);
    eval_shield_ = std::make_unique<DynamicShield>(DynamicShieldConfig{}, limits);
  }
}

Td3Trainer::~Td3Trainer() = default;

void Td3Trainer::resume() {
  const std::string dir = resolve_checkpoint_dir(outputs_.resume_dir);
  state_ = load_training_checkpoint(dir, td3_);
  log_ << "resumed from " << dir << " at step " << state_.step << ", episode " << state_.episode << "\n";
  drop_rows_after(stem_ + "_episodes.csv", 1, state_.step);
  drop_rows_after(stem_ + "_losses.csv", 0, state_.step);
  drop_rows_after(stem_ + "_eval.csv", 0, state_.step);
}

void Td3Trainer::open_logs(bool append) {
  episodes_csv_ = CsvLog(stem_ + "_episodes.csv",
                           {"episode", "step", "outcome", "return", "length", "time_s", "goal_distance"}, append);
  losses_csv_ = CsvLog(stem_ + "_losses.csv", {"step", "critic_loss", "actor_loss", "sigma"}, append);
  eval_csv_ = CsvLog(stem_ + "_eval.csv",
                       {"step", "episodes", "success_rate", "collision_rate", "timeout_rate", "mean_time_s",
                        "mean_return"},
                     append);
}

EvalResult Td3Trainer::run() {
  t0_ = window_start_ = std::chrono::steady_clock::now();
  start_episode();
  episode_return_ = 0.0;
  while (state_.step < config_.total_steps) train_step();
  const EvalResult final_result = evaluate();
  if (config_.checkpoint_every > 0) checkpoint();
  save_actor(outputs_.out_path);
  return final_result;
}

void Td3Trainer::start_episode() {
  if (config_.curriculum_steps > 0) {
    const double f =
        std::min(1.0, static_cast<double>(state_.step) / static_cast<double>(config_.curriculum_steps));
    env_.set_goal_max(config_.curriculum_goal_max + f * (config_.env.goal_max - config_.curriculum_goal_max));
  }
  const float* o = env_.reset(training_episode_seed(config_.seed, static_cast<std::uint64_t>(state_.episode)));
  std::copy(o, o + config_.td3.obs_dim, obs_.begin());
  if (shield_) shield_->reset();
}

void Td3Trainer::train_step() {
  choose_action();
  if (shield_) shield_action(*shield_, env_, action_);
  const NavStep s = env_.step(action_);
  store(s);
  update();
  if (s.outcome != EpisodeOutcome::Running) finish_episode(s);
  const std::int64_t step = state_.step;
  if (step % config_.log_every == 0) log_progress();
  if (config_.eval_every > 0 && step % config_.eval_every == 0 && step < config_.total_steps) evaluate();
  if (config_.checkpoint_every > 0 && step % config_.checkpoint_every == 0) checkpoint();
}

void Td3Trainer::choose_action() {
  if (state_.step < config_.start_steps) {
    action_[0] = static_cast<float>(rng_.uniform(-1.0, 1.0));
    action_[1] = static_cast<float>(rng_.uniform(-1.0, 1.0));
  } else {
    td3_.act(obs_.data(), action_);
    config_.noise.apply(action_, 2, state_.step, rng_);
  }
}

void Td3Trainer::store(const NavStep& s) {
  td3_.add_transition(obs_.data(), action_, static_cast<float>(s.reward), s.obs, s.terminal);
  std::copy(s.obs, s.obs + config_.td3.obs_dim, obs_.begin());
  episode_return_ += s.reward;
  ++state_.step;
}

void Td3Trainer::update() {
  for (int u = 0; u < config_.updates_per_step; ++u) {
    const Td3Losses l = td3_.update(rng_);
    if (l.critic_updated) {
      ++updates_window_;
      last_losses_.critic_loss = l.critic_loss;
      last_losses_.critic_updated = true;
    }
    if (l.actor_updated) last_losses_.actor_loss = l.actor_loss;
  }
}

void Td3Trainer::finish_episode(const NavStep& s) {
  episodes_csv_.add({std::to_string(state_.episode), std::to_string(state_.step), outcome_name(s.outcome),
                            fmt(episode_return_), std::to_string(env_.steps()), fmt(env_.elapsed()),
                            fmt(env_.goal_distance())});
  recent_.push_back(s.outcome == EpisodeOutcome::Goal ? 1 : 0);
  if (recent_.size() > 100) recent_.pop_front();
  return_sum_window_ += episode_return_;
  ++episodes_window_;
  ++state_.episode;
  episode_return_ = 0.0;
  start_episode();
}

void Td3Trainer::log_progress() {
  const std::int64_t step = state_.step;
  const auto now = std::chrono::steady_clock::now();
  const double window_s = std::chrono::duration<double>(now - window_start_).count();
  const double total_s = std::chrono::duration<double>(now - t0_).count();
  int goals = 0;
  for (const int g : recent_) goals += g;
  char line[256];
  std::snprintf(line, sizeof line,
                "step %lld/%lld episodes %lld success(last %zu) %.2f mean_return %.2f critic %.4g actor %.4g "
                "updates/s %.0f sigma %.3f goal_max %.2f elapsed %.0f s\n",
                static_cast<long long>(step), static_cast<long long>(config_.total_steps),
                static_cast<long long>(state_.episode), recent_.size(),
                recent_.empty() ? 0.0 : static_cast<double>(goals) / recent_.size(),
                episodes_window_ ? return_sum_window_ / episodes_window_ : 0.0, last_losses_.critic_loss,
                last_losses_.actor_loss, window_s > 0 ? updates_window_ / window_s : 0.0,
                step < config_.start_steps ? 1.0 : config_.noise.sigma(step), env_.goal_max(), total_s);
  log_ << line;
  log_.flush();
  losses_csv_.add({std::to_string(step), fmt(last_losses_.critic_loss), fmt(last_losses_.actor_loss),
                          fmt(config_.noise.sigma(step))});
  return_sum_window_ = 0.0;
  episodes_window_ = 0;
  updates_window_ = 0;
  window_start_ = now;
}

EvalResult Td3Trainer::evaluate() {
  EvalResult r = evaluate_actor(td3_.actor(), eval_env_, config_.eval_episodes, eval_seed_, eval_shield_.get());
  eval_csv_.add({std::to_string(state_.step), std::to_string(r.episodes), fmt(r.success_rate()),
                        fmt(r.collision_rate()), fmt(r.timeout_rate()), fmt(r.mean_time_s), fmt(r.mean_return)});
  log_ << "eval step " << state_.step << " " << r.to_json() << "\n";
  // Ties go to the later policy: it has seen more data.
  if (r.success_rate() - 0.5 * r.collision_rate() >= state_.best_success) {
    state_.best_success = r.success_rate() - 0.5 * r.collision_rate();
    save_actor(best_path_);
    log_ << "  new best -> " << best_path_ << "\n";
  }
  log_.flush();
  return r;
}

void Td3Trainer::save_actor(const std::string& path) {
  save_mlp(td3_.actor(), path, training_metadata(config_, outputs_.command_line, state_.step));
}

void Td3Trainer::checkpoint() {
  // The logs already hold every row up to this step (CsvLog writes each row as it is added).
  save_training_checkpoint(checkpoint_dir_, td3_, state_, outputs_.checkpoint_hook);
  save_actor(outputs_.out_path);
}

EvalResult train_td3(Td3TrainingConfig config, const TrainingOutputs& outputs, std::ostream& log) {
  return Td3Trainer(std::move(config), outputs, log).run();
}

}  // namespace fhdrl
