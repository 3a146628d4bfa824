#include <fhdrl/control/recovery.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/planning/path_utils.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <queue>
#include <utility>
#include <unordered_set>

namespace fhdrl {
namespace {

// Done once within `tolerance` of the target, Failed once past the timeout, empty while running.
std::optional<RecoveryOutput::Status> end_status(double remaining, double tolerance, double elapsed, double timeout) {
  if (remaining <= tolerance) return RecoveryOutput::Status::Done;
  if (elapsed > timeout) return RecoveryOutput::Status::Failed;
  return std::nullopt;
}

// A velocity of sign `sign` on a constant-deceleration profile that stops at the end of
// `remaining`, at most max_speed, at least min_speed, and one control period's ramp from `now`.
double braking_command(double remaining, double sign, double max_speed, double min_speed, double accel, double now,
                       double dt) {
  const double speed = std::clamp(std::sqrt(2.0 * accel * remaining), std::min(min_speed, max_speed), max_speed);
  const double dv = accel * std::max(dt, 0.0);
  return std::clamp(sign * speed, now - dv, now + dv);
}

}  // namespace

RecoveryBehavior::~RecoveryBehavior() = default;

void RecoveryBehavior::set_path(const Path&) {}

void RecoveryBehavior::set_track(const Path&) {}

void RecoveryBehavior::reset_from(std::size_t) { reset(); }

void SpinConfig::validate() const {
  require(std::isfinite(angle) && angle != 0.0, "SpinConfig.angle", "finite and non-zero", angle);
  require(std::isfinite(max_angular_vel) && max_angular_vel > 0.0, "SpinConfig.max_angular_vel", "finite and > 0",
          max_angular_vel);
  require(std::isfinite(min_angular_vel) && min_angular_vel > 0.0 && min_angular_vel <= max_angular_vel,
          "SpinConfig.min_angular_vel", "in (0, max_angular_vel]", min_angular_vel);
  require(std::isfinite(angular_accel) && angular_accel > 0.0, "SpinConfig.angular_accel", "finite and > 0",
          angular_accel);
  require(std::isfinite(tolerance) && tolerance > 0.0, "SpinConfig.tolerance", "finite and > 0", tolerance);
  require(timeout_s > 0.0, "SpinConfig.timeout_s", "> 0", timeout_s);
  collision.validate();
}

Spin::Spin(const SpinConfig& config) : config_((config.validate(), config)), checker_(config.collision) {}

void Spin::reset() {
  started_ = false;
  turned_ = 0.0;
}

RecoveryOutput Spin::update(const ControlInput& in) {
  if (!started_) {
    started_ = true;
    start_time_ = in.time;
    last_yaw_ = in.pose.yaw;
    turned_ = 0.0;
  } else {
    // Summing wrapped increments counts full turns that the yaw itself forgets.
    turned_ += wrap_angle(in.pose.yaw - last_yaw_);
    last_yaw_ = in.pose.yaw;
  }
  RecoveryOutput out;
  const double sign = config_.angle > 0.0 ? 1.0 : -1.0;
  const double remaining = std::abs(config_.angle) - sign * turned_;
  if (const auto end = end_status(remaining, config_.tolerance, in.time - start_time_, config_.timeout_s)) {
    out.status = *end;
    return out;
  }
  if (in.costmap != nullptr && checker_.rotation_collides(*in.costmap, in.pose, sign * remaining)) {
    out.status = RecoveryOutput::Status::Failed;
    return out;
  }
  // Brake on a constant-deceleration profile so the turn stops at the target rather than past it.
  out.command.omega = braking_command(remaining, sign, config_.max_angular_vel, config_.min_angular_vel,
                                      config_.angular_accel, in.velocity.omega, in.dt);
  return out;
}

void BackUpConfig::validate() const {
  require(std::isfinite(distance) && distance > 0.0, "BackUpConfig.distance", "finite and > 0", distance);
  require(std::isfinite(speed) && speed > 0.0, "BackUpConfig.speed", "finite and > 0", speed);
  require(std::isfinite(linear_accel) && linear_accel > 0.0, "BackUpConfig.linear_accel", "finite and > 0",
          linear_accel);
  require(std::isfinite(tolerance) && tolerance > 0.0, "BackUpConfig.tolerance", "finite and > 0", tolerance);
  require(timeout_s > 0.0, "BackUpConfig.timeout_s", "> 0", timeout_s);
  require(std::isfinite(scan_margin) && scan_margin >= 0.0, "BackUpConfig.scan_margin", "finite and >= 0",
          scan_margin);
  collision.validate();
}

BackUp::BackUp(const BackUpConfig& config) : config_((config.validate(), config)), checker_(config.collision) {}

void BackUp::reset() { started_ = false; }

RecoveryOutput BackUp::update(const ControlInput& in) {
  if (!started_) {
    started_ = true;
    start_time_ = in.time;
    start_position_ = in.pose.position();
  }
  RecoveryOutput out;
  const double remaining = config_.distance - (in.pose.position() - start_position_).norm();
  if (const auto end = end_status(remaining, config_.tolerance, in.time - start_time_, config_.timeout_s)) {
    out.status = *end;
    return out;
  }
  const Twist reverse{-config_.speed, 0.0};
  const bool costmap_blocked =
      in.costmap != nullptr &&
      checker_.trajectory_collides(*in.costmap, in.pose, reverse, remaining / config_.speed + 1.0, remaining);
  const bool scan_blocked =
      in.scan != nullptr &&
      scan_blocks_motion(*in.scan, -1.0, config_.collision.robot_radius, remaining + config_.scan_margin);
  if (costmap_blocked || scan_blocked) {
    out.status = RecoveryOutput::Status::Failed;
    return out;
  }
  const double dv = config_.linear_accel * std::max(in.dt, 0.0);
  out.command.v = std::clamp(reverse.v, in.velocity.v - dv, in.velocity.v + dv);
  return out;
}

void WaitConfig::validate() const {
  require(std::isfinite(duration_s) && duration_s >= 0.0, "WaitConfig.duration_s", "finite and >= 0", duration_s);
}

Wait::Wait(const WaitConfig& config) : config_(config) { config_.validate(); }

RecoveryOutput Wait::update(const ControlInput& in) {
  if (!started_) {
    started_ = true;
    start_time_ = in.time;
  }
  RecoveryOutput out;
  if (in.time - start_time_ >= config_.duration_s) out.status = RecoveryOutput::Status::Done;
  return out;
}

void EscapeConfig::validate() const {
  require(std::isfinite(step) && step > 0.0, "EscapeConfig.step", "finite and > 0", step);
  require(std::isfinite(turn) && turn > 0.0 && turn <= M_PI / 2.0, "EscapeConfig.turn", "in (0, pi/2]", turn);
  require(std::isfinite(search_radius) && search_radius >= step, "EscapeConfig.search_radius", ">= step",
          search_radius);
  require(max_expansions > 0, "EscapeConfig.max_expansions", "> 0", max_expansions);
  require(std::isfinite(fine_step) && fine_step > 0.0 && fine_step <= search_radius, "EscapeConfig.fine_step",
          "in (0, search_radius]", fine_step);
  require(std::isfinite(fine_turn) && fine_turn > 0.0 && fine_turn <= M_PI / 2.0, "EscapeConfig.fine_turn",
          "in (0, pi/2]", fine_turn);
  require(fine_max_expansions > 0, "EscapeConfig.fine_max_expansions", "> 0", fine_max_expansions);
  require(std::isfinite(lookahead) && lookahead > 0.0, "EscapeConfig.lookahead", "finite and > 0", lookahead);
  require(std::isfinite(align_tolerance) && align_tolerance > 0.0 && align_tolerance < M_PI,
          "EscapeConfig.align_tolerance", "in (0, pi)", align_tolerance);
  require(std::isfinite(progress) && progress > 0.0, "EscapeConfig.progress", "finite and > 0", progress);
  require(std::isfinite(speed) && speed > 0.0, "EscapeConfig.speed", "finite and > 0", speed);
  require(std::isfinite(angular_speed) && angular_speed > 0.0, "EscapeConfig.angular_speed", "finite and > 0",
          angular_speed);
  require(std::isfinite(linear_accel) && linear_accel > 0.0, "EscapeConfig.linear_accel", "finite and > 0",
          linear_accel);
  require(std::isfinite(angular_accel) && angular_accel > 0.0, "EscapeConfig.angular_accel", "finite and > 0",
          angular_accel);
  require(max_searches > 0, "EscapeConfig.max_searches", "> 0", max_searches);
  require(timeout_s > 0.0, "EscapeConfig.timeout_s", "> 0", timeout_s);
  collision.validate();
}

namespace {

constexpr double kEscapeDistanceTolerance = 0.005;  // m
constexpr double kEscapeAngleTolerance = 0.02;      // rad

Pose2 after(const Pose2& p, const EscapeMove& m) {
  Pose2 q = p;
  q.x += m.distance * std::cos(p.yaw);
  q.y += m.distance * std::sin(p.yaw);
  q.yaw = wrap_angle(p.yaw + m.angle);
  return q;
}


// What an escape aims for. With a path: a pose `progress` metres further along it than the start
// (or near its end) that faces the point `lookahead` metres beyond, which is what a path follower
// steers at. Without one: a pose from which the box may turn all the way round.
class EscapeTarget {
 public:
  EscapeTarget(const Path& path, const Pose2& start, const EscapeConfig& config, const CollisionChecker& checker,
               const Costmap& costmap)
      : path_(path), config_(config), checker_(checker), costmap_(costmap), arc_(path.size(), 0.0) {
    if (path.size() < 2) return;
    for (std::size_t i = 1; i < path.size(); ++i) arc_[i] = arc_[i - 1] + (path[i] - path[i - 1]).norm();
    // Only the part of the path the search can reach is projected onto, so one that loops back
    // past the robot later is not mistaken for progress.
    first_ = project_onto_path(path, start.position()).segment;
    const double reach = arc_[first_] + config.search_radius + config.progress + config.lookahead + 1.0;
    const auto last = static_cast<std::size_t>(std::upper_bound(arc_.begin(), arc_.end(), reach) - arc_.begin());
    window_ = std::max<std::size_t>(1, last - first_);
    goal_along_ = std::min(along(start.position()) + config.progress, arc_.back() - 0.05);
  }

  bool reached(const Pose2& p) const {
    if (path_.size() < 2) return !checker_.rotation_collides(costmap_, p, 2.0 * M_PI);
    return along(p.position()) >= goal_along_ - 1e-9 && std::abs(heading_error(p)) <= config_.align_tolerance;
  }

  /// Moves still needed at least: a step gains at most `step` along the path, a turn `turn` of heading.
  double estimate(const Pose2& p) const {
    if (path_.size() < 2) return 0.0;
    return std::max(0.0, goal_along_ - along(p.position())) / config_.step +
           std::max(0.0, std::abs(heading_error(p)) - config_.align_tolerance) / config_.turn;
  }

 private:
  double along(const Vec2& p) const {
    const PathProjection proj = project_onto_path(path_, p, first_, window_);
    const std::size_t next = std::min(proj.segment + 1, arc_.size() - 1);
    return arc_[proj.segment] + proj.t * (arc_[next] - arc_[proj.segment]);
  }

  double heading_error(const Pose2& p) const {
    const Vec2 to = carrot_point(path_, p.position(), config_.lookahead, first_, window_).point - p.position();
    return to.norm() < 0.1 ? 0.0 : wrap_angle(std::atan2(to.y(), to.x()) - p.yaw);  // at the end: any heading
  }

  const Path& path_;
  const EscapeConfig& config_;
  const CollisionChecker& checker_;
  const Costmap& costmap_;
  std::vector<double> arc_;  ///< arc length at each vertex
  std::size_t first_ = 0, window_ = 1;
  double goal_along_ = 0.0;
};

// The moves in order, consecutive steps of one kind and sign merged into one.
std::vector<EscapeMove> merged(const std::vector<EscapeMove>& moves) {
  std::vector<EscapeMove> out;
  for (const EscapeMove& m : moves) {
    if (!out.empty() && m.distance * out.back().distance > 0.0)
      out.back().distance += m.distance;
    else if (!out.empty() && m.angle * out.back().angle > 0.0)
      out.back().angle += m.angle;
    else
      out.push_back(m);
  }
  return out;
}

}  // namespace

Escape::Escape(const EscapeConfig& config)
    : config_((config.validate(), config)), fine_(config), checker_(config.collision) {
  fine_.step = config.fine_step;
  fine_.turn = config.fine_turn;
  fine_.max_expansions = config.fine_max_expansions;
}

void Escape::reset() {
  started_ = false;
  fine_moves_ = false;
  turn_clear_ = false;
  moves_.clear();
  next_ = 0;
  searches_ = 0;
}

bool Escape::first_search(const Costmap& costmap, const Pose2& start) {
  for (const bool turn_clear : {false, true}) {
    if (turn_clear && path_.size() < 2) break;  // without a path the first round aimed for a turn already
    turn_clear_ = turn_clear;
    for (const bool fine : {false, true}) {
      fine_moves_ = fine;
      if (search(costmap, start, fine ? fine_ : config_)) return true;
    }
  }
  return false;
}

bool Escape::search(const Costmap& costmap, const Pose2& start, const EscapeConfig& config) {
  moves_.clear();
  next_ = 0;
  static const Path kNoPath;
  const EscapeTarget target(turn_clear_ ? kNoPath : path_, start, config, checker_, costmap);
  if (target.reached(start)) return true;

  // Poses are told apart by half a step of position and one turn of heading.
  const double step = config.step;
  const double cell = 0.5 * step;
  const std::int64_t bins = std::max<std::int64_t>(1, std::llround(2.0 * M_PI / config.turn));
  const auto key = [&](const Pose2& p) {
    const std::int64_t ix = std::llround((p.x - start.x) / cell) + (1 << 20);
    const std::int64_t iy = std::llround((p.y - start.y) / cell) + (1 << 20);
    const std::int64_t ia = std::llround((wrap_angle(p.yaw - start.yaw) + M_PI) / (2.0 * M_PI) * bins) % bins;
    return (ix << 42) | (iy << 21) | ia;
  };
  struct Node {
    Pose2 pose;
    int parent;
    int moves;
    EscapeMove move;
  };
  // A*: every move costs one, the target's estimate guides the search towards it.
  using Entry = std::pair<double, int>;  // moves so far plus estimate, node
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const EscapeMove kMoves[] = {{step, 0.0}, {-step, 0.0}, {0.0, config.turn}, {0.0, -config.turn}};
  std::vector<Node> nodes{{start, -1, 0, {}}};
  std::unordered_set<std::int64_t> seen{key(start)};
  open.push({target.estimate(start), 0});
  for (int expanded = 0; !open.empty() && expanded < config.max_expansions; ++expanded) {
    const int head = open.top().second;
    open.pop();
    const Pose2 from = nodes[head].pose;
    for (const EscapeMove& m : kMoves) {
      const Pose2 to = after(from, m);
      if ((to.position() - start.position()).norm() > config.search_radius) continue;
      const std::int64_t k = key(to);
      if (seen.count(k)) continue;
      const bool blocked =
          m.distance != 0.0
              ? checker_.trajectory_collides(costmap, from, Twist{std::copysign(config_.speed, m.distance), 0.0},
                                             step / config_.speed + 1.0, step)
              : checker_.rotation_collides(costmap, from, m.angle);
      if (blocked) continue;  // perhaps reachable another way: not marked seen
      seen.insert(k);
      const int index = static_cast<int>(nodes.size());
      nodes.push_back({to, head, nodes[head].moves + 1, m});
      if (!target.reached(to)) {
        open.push({nodes[index].moves + target.estimate(to), index});
        continue;
      }
      std::vector<EscapeMove> found;  // back to the start, then reversed
      for (int i = index; nodes[i].parent >= 0; i = nodes[i].parent) found.push_back(nodes[i].move);
      std::reverse(found.begin(), found.end());
      moves_ = merged(found);
      return true;
    }
  }
  return false;
}

void Escape::begin_move(const Pose2& pose) {
  move_start_ = pose;
  last_yaw_ = pose.yaw;
  turned_ = 0.0;
}

RecoveryOutput Escape::update(const ControlInput& in) {
  RecoveryOutput out;
  if (in.costmap == nullptr) {
    out.status = RecoveryOutput::Status::Failed;  // nothing to plan on or check against
    return out;
  }
  if (!started_) {
    started_ = true;
    start_time_ = in.time;
    searches_ = 1;
    if (!first_search(*in.costmap, in.pose)) {
      out.status = RecoveryOutput::Status::Failed;  // no way out within reach
      return out;
    }
    begin_move(in.pose);
  }
  if (in.time - start_time_ > config_.timeout_s) {
    out.status = RecoveryOutput::Status::Failed;
    return out;
  }
  double remaining = 0.0;
  while (next_ < moves_.size()) {
    const EscapeMove& m = moves_[next_];
    if (m.distance != 0.0) {
      remaining = std::abs(m.distance) - (in.pose.position() - move_start_.position()).norm();
      if (remaining > kEscapeDistanceTolerance) break;
    } else {
      turned_ += wrap_angle(in.pose.yaw - last_yaw_);
      last_yaw_ = in.pose.yaw;
      remaining = std::abs(m.angle) - (m.angle > 0.0 ? turned_ : -turned_);
      if (remaining > kEscapeAngleTolerance) break;
    }
    ++next_;
    begin_move(in.pose);
  }
  if (next_ == moves_.size()) {
    out.status = RecoveryOutput::Status::Done;
    return out;
  }
  const EscapeMove m = moves_[next_];
  const double sign = (m.distance != 0.0 ? m.distance : m.angle) > 0.0 ? 1.0 : -1.0;
  const bool blocked =
      m.distance != 0.0
          ? checker_.trajectory_collides(*in.costmap, in.pose, Twist{sign * config_.speed, 0.0},
                                         remaining / config_.speed + 1.0, remaining)
          : checker_.rotation_collides(*in.costmap, in.pose, sign * remaining);
  if (blocked) {
    // The map changed, or the robot drifted off the searched poses: search again from here.
    if (searches_ >= config_.max_searches) {
      out.status = RecoveryOutput::Status::Failed;
      return out;
    }
    ++searches_;
    if (!search(*in.costmap, in.pose, fine_moves_ ? fine_ : config_)) {
      out.status = RecoveryOutput::Status::Failed;
      return out;
    }
    begin_move(in.pose);
    if (moves_.empty()) out.status = RecoveryOutput::Status::Done;
    return out;  // holds still this period; the new moves start on the next
  }
  if (m.distance != 0.0)
    out.command.v = braking_command(remaining, sign, config_.speed, 0.01, config_.linear_accel, in.velocity.v, in.dt);
  else
    out.command.omega = braking_command(remaining, sign, config_.angular_speed, 0.1, config_.angular_accel,
                                        in.velocity.omega, in.dt);
  return out;
}

RecoverySequence::RecoverySequence(std::vector<std::unique_ptr<RecoveryBehavior>> behaviours,
                                   std::unique_ptr<RecoveryBehavior> last_resort)
    : behaviours_(std::move(behaviours)), last_resort_(std::move(last_resort)) {
  for (const auto& b : behaviours_)
    if (!b) throw ParameterError("RecoverySequence.behaviours", "must not hold a null behaviour");
}

void RecoverySequence::reset() {
  for (auto& b : behaviours_) b->reset();
  if (last_resort_) last_resort_->reset();
  outcomes_.clear();
  current_ = 0;
  started_ = false;
  last_resort_state_ = LastResort::Pending;
}

void RecoverySequence::reset_to_last_resort(std::size_t stage) {
  reset();
  if (!last_resort_) return;
  last_resort_->reset_from(stage);
  current_ = behaviours_.size();
  last_resort_state_ = LastResort::Running;
}

RecoveryOutput RecoverySequence::update(const ControlInput& in) {
  if (!started_) {
    started_ = true;
    start_pose_ = in.pose;
  }
  while (current_ < behaviours_.size()) {
    const RecoveryOutput out = behaviours_[current_]->update(in);
    if (out.status == RecoveryOutput::Status::Running) return out;
    outcomes_.push_back(out.status);
    ++current_;
    // The next behaviour starts in this same step, so no control period is wasted on a zero command.
    if (current_ < behaviours_.size()) behaviours_[current_]->reset();
  }
  if (last_resort_state_ == LastResort::Pending) {
    constexpr double kUnmovedM = 0.01, kUnmovedRad = 0.05;
    const bool unmoved = (in.pose.position() - start_pose_.position()).norm() < kUnmovedM &&
                         std::abs(wrap_angle(in.pose.yaw - start_pose_.yaw)) < kUnmovedRad;
    last_resort_state_ = last_resort_ && unmoved ? LastResort::Running : LastResort::Skipped;
  }
  if (last_resort_state_ == LastResort::Running) {
    const RecoveryOutput out = last_resort_->update(in);
    if (out.status == RecoveryOutput::Status::Running) return out;
    outcomes_.push_back(out.status);
    last_resort_state_ = LastResort::Ended;
  }
  RecoveryOutput done;
  done.status = RecoveryOutput::Status::Done;
  return done;
}

void RecoverySequence::set_track(const Path& track) {
  for (auto& b : behaviours_) b->set_track(track);
  if (last_resort_) last_resort_->set_track(track);
}

void RecoverySequence::set_path(const Path& path) {
  for (auto& b : behaviours_) b->set_path(path);
  if (last_resort_) last_resort_->set_path(path);
}

std::string RecoverySequence::current_name() const {
  if (current_ < behaviours_.size()) return behaviours_[current_]->name();
  return last_resort_state_ == LastResort::Running ? last_resort_->name() : std::string();
}

RecoverySequence make_default_recovery(const WaitConfig& wait, const BackUpConfig& back_up, const SpinConfig& spin,
                                       const std::optional<EscapeConfig>& escape,
                                       const std::optional<RetraceConfig>& retrace) {
  std::vector<std::unique_ptr<RecoveryBehavior>> behaviours;
  behaviours.push_back(std::make_unique<Wait>(wait));
  behaviours.push_back(std::make_unique<BackUp>(back_up));
  behaviours.push_back(std::make_unique<Spin>(spin));
  std::vector<std::unique_ptr<RecoveryBehavior>> last;
  if (escape) last.push_back(std::make_unique<Escape>(*escape));
  if (retrace) last.push_back(std::make_unique<Retrace>(*retrace));
  std::unique_ptr<RecoveryBehavior> last_resort;
  if (last.size() == 1) last_resort = std::move(last.front());
  else if (last.size() > 1) last_resort = std::make_unique<Fallback>(std::move(last));
  return RecoverySequence(std::move(behaviours), std::move(last_resort));
}

}  // namespace fhdrl
