#include <fhdrl/control/collision_checker.hpp>
#include <fhdrl/control/dynamic_shield.hpp>
#include <fhdrl/control/recovery.hpp>
#include <fhdrl/control/regulated_pure_pursuit.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/exploration/explorable_area.hpp>
#include <fhdrl/exploration/moved_obstacle_eraser.hpp>
#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>
#include <fhdrl/frontier/incremental_frontiers.hpp>
#include <fhdrl/mapping/mapper.hpp>
#include <fhdrl/planning/astar.hpp>
#include <fhdrl/planning/inflation.hpp>
#include <fhdrl/planning/path_utils.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>
#include <fhdrl/sim/simulation.hpp>
#include <fhdrl/sim/start_pose.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace fhdrl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Shortcuts of the simplified plan stay below this cost, i.e. out of the band a cost-aware A*
// avoided, so simplification never pulls the path towards walls.
constexpr int kSimplifyCostLimit = 128;

}  // namespace

struct ExplorationTrial::Impl {
  // What the loop pursues: a frontier's goal point and the bookkeeping that decides when to give up.
  struct Goal {
    Vec2 point;
    double h = 0.0;
    double since = 0.0;            // s, when it was adopted
    double best_remaining = kInf;  // m of plan left, the best seen since the last plan
    double last_progress = 0.0;    // s
    int recoveries = 0;
  };
  enum class Mode { Idle, Following, Recovering, Facing };

  OccupancyGrid truth;
  ExplorationConfig config;
  Simulation sim;
  std::unique_ptr<Mapper> mapper;
  CostmapInflater inflater;
  Costmap costmap;
  FrontierDetector detector;
  // The frontier clusters of the robot's map, kept up to date from every change the mapper reports:
  // a selection then costs the path field and the goal search, not a pass over the whole grid.
  IncrementalFrontierDetector clusters;
  std::unique_ptr<FrontierSelector> selector;
  AStarPlanner planner;
  std::unique_ptr<Controller> controller;
  RecoverySequence recovery;
  ExplorableArea area;
  MovedObstacleEraser eraser;
  DynamicShield shield;
  CollisionChecker static_check;  // the classical controller's (box-aware), for the shield's commands
  int steps_per_tick = 1;
  double dt = 0.05;

  TrialResult result;
  bool done = false;
  int seen_dynamic_collisions = 0;
  Twist command;
  Mode mode = Mode::Idle;

  std::vector<Frontier> frontiers;   // last detection, all of them
  std::vector<Frontier> candidates;  // reachable, not blacklisted
  bool map_dirty = true;
  CellRect map_changed;  // cells the mapper changed since the costmap was refreshed
  bool force_select = true;
  bool goal_reached = false;
  double next_map_update = 0.0;
  double next_reselect = 0.0;
  double next_timeline = 0.0;
  double no_frontier_since = -1.0;
  double waiting_since = -1.0;  // the loop is waiting for moving obstacles' marks to clear before it ends
  double blocked_since = -1.0;

  std::optional<Goal> goal;
  PlanResult plan_result;
  PlanResult what_if_plan;  // scratch: a plan on the map without moving obstacles' marks
  Path plan;
  double last_plan_time = -kInf;
  std::optional<Vec2> last_recovery_start;  ///< estimated position where the last recovery began
  int repeats_here = 0;  ///< recoveries in a row that began there, less one
  Path recent_track;  ///< estimated positions at least 2 cm apart, the last 200-400 of them
  // A goal given up on. It stays in force until no other frontier is left; then every entry with
  // strikes to spare is lifted once more, so a goal that failed for a passing reason (a moving
  // obstacle, a map that was still growing) is retried before the run declares itself complete.
  // A goal given up while something moving was on the map is delayed instead: it is a candidate
  // again after loop.moving_obstacle_delay_s and costs no strike (for moving_obstacle_patience_s at most).
  struct BlacklistEntry {
    Vec2 point;
    int strikes = 1;
    bool active = true;
    FrontierFate reason = FrontierFate::GivenUpStalled;  // of the last give-up
    double first_delay = -kInf;    // s, the first delay of the current run of delays
    double delayed_until = -kInf;
    double last_delay_end = -kInf; // s, when the last delay ran out  // s; active until then when the last give-up was a delay
  };
  std::vector<BlacklistEntry> blacklist;
  std::vector<std::pair<Vec2, double>> preempted;  // goal points left for a better one, and when
  Pose2 home;                     // the start pose, where return_to_start drives back to
  bool returning = false;         // exploration has ended; driving back to the start pose

  Impl(const OccupancyGrid& ground_truth, const ExplorationConfig& cfg, const Pose2& start, std::uint64_t seed,
       std::unique_ptr<Controller> ctrl, std::unique_ptr<FrontierSelector> chooser)
      : truth(ground_truth),
        config((cfg.validate(), cfg)),  // validated before any member is built from it
        sim(truth, config.sim, start, seed),
        mapper(make_mapper(config.mapper, truth.geometry, config.mapping)),
        inflater(config.inflation),
        costmap(truth.geometry),  // all unknown, as the mapper starts
        detector(config.frontier),
        clusters(config.frontier),
        selector(chooser ? std::move(chooser) : make_selector(config.selector, config.heuristic)),
        planner(config.planner, config.inflation),
        controller(ctrl ? std::move(ctrl) : std::make_unique<RegulatedPurePursuit>(config.controller)),
        recovery(make_default_recovery(
            {}, {}, {}, config.loop.escape ? std::optional<EscapeConfig>(EscapeConfig{}) : std::nullopt,
            config.loop.retrace ? std::optional<RetraceConfig>(RetraceConfig{}) : std::nullopt)),
        area(truth, start, config.inflation, config.sim.treat_unknown_as_solid),
        eraser(truth.geometry, config.mapping, config.moved_obstacles),
        shield(config.shield, CommandLimits{config.controller.max_linear_vel, config.controller.max_linear_vel,
                                            config.controller.max_angular_vel}),
        static_check(config.controller.collision),
        home(start) {
    steps_per_tick = static_cast<int>(std::lround(config.sim.physics_hz / config.loop.control_hz));
    dt = 1.0 / config.loop.control_hz;
    result.explorable_area_m2 = area.area_m2();
    result.time_limit_s = config.loop.time_limit_s > 0.0
                              ? config.loop.time_limit_s
                              : std::max(kDefaultTimeLimitS, config.loop.time_limit_per_m2_s * result.explorable_area_m2);
    result.trajectory.push_back(start.position());
    if (sim.scan_ready()) integrate_scan();
  }

  void integrate_scan() {
    shield.observe(sim.last_scan(), sim.estimated_sensor_pose(), sim.time());
    eraser.observe(sim.last_scan(), sim.estimated_sensor_pose(), sim.time(), *mapper);
    mapper->integrate(sim.last_scan(), sim.estimated_sensor_pose());
    note_map_change(mapper->last_changed());
  }

  void note_map_change(const CellRect& changed) {
    map_changed = map_changed.united(changed);
    area.track(mapper->grid(), changed);
    clusters.update(mapper->grid(), changed);
    map_dirty = true;
  }

  // Marks of moving obstacles that have left are set back to what the cells were before.
  void take_back_moved_obstacles(double t) { set_back(eraser.take_back(t, mapper->grid())); }

  // Sets cells the eraser handed back to their earlier state; false when there were none.
  bool set_back(const std::vector<std::pair<Cell, CellState>>& cells) {
    if (cells.empty()) return false;
    note_map_change(mapper->reset_cells(cells));
    result.moving_marks_taken_back = eraser.taken_back();
    return true;
  }

  void refresh_costmap() {
    if (!map_dirty) return;
    inflater.inflate_region(mapper->grid(), map_changed, costmap);
    map_changed = {};
    map_dirty = false;
  }

  // A goal given up for a better one may not win back the robot by preemption for a while:
  // scores shift as the robot moves, and without this two frontiers can trade places forever.
  bool recently_preempted(const Vec2& point, double t) const {
    for (const auto& [p, when] : preempted)
      if (t - when < config.loop.preemption_tabu_s && (p - point).norm() < config.loop.goal_match_radius_m) return true;
    return false;
  }

  bool near(const BlacklistEntry& b, const Frontier& f) const {
    const double r2 = config.loop.blacklist_radius_m * config.loop.blacklist_radius_m;
    return (f.centroid - b.point).squaredNorm() < r2 || (f.goal && (*f.goal - b.point).squaredNorm() < r2);
  }

  // The first entry in force that hides `f`, or null.
  const BlacklistEntry* active_entry(const Frontier& f) const {
    for (const BlacklistEntry& b : blacklist)
      if (b.active && near(b, f)) return &b;
    return nullptr;
  }

  bool blacklisted(const Frontier& f) const { return active_entry(f) != nullptr; }

  // Delayed goals whose time has come are candidates again; true while some delay still runs.
  bool release_delayed(double t) {
    bool pending = false;
    for (BlacklistEntry& b : blacklist) {
      if (!b.active || b.delayed_until == -kInf) continue;
      if (t >= b.delayed_until) {
        b.active = false;
        b.last_delay_end = b.delayed_until;
        b.delayed_until = -kInf;
      } else {
        pending = true;
      }
    }
    return pending;
  }

  // Lifts the entries (with strikes to spare) that hide a reachable frontier; true if any did.
  // Delayed entries come back by themselves, when their delay has run.
  bool pardon_blacklisted() {
    bool lifted = false;
    for (BlacklistEntry& b : blacklist) {
      if (!b.active || b.strikes >= config.loop.max_strikes || b.delayed_until > -kInf) continue;
      for (const Frontier& f : frontiers)
        if (f.reachable() && near(b, f)) {
          b.active = false;
          lifted = true;
          break;
        }
    }
    return lifted;
  }

  // The estimate against the truth, once per control period while exploring.
  void note_localization() {
    const Pose2 truth_pose = sim.pose(), est = sim.estimated_pose();
    const double exy = (est.position() - truth_pose.position()).norm();
    const double eyaw = std::abs(wrap_angle(est.yaw - truth_pose.yaw));
    LocalizationStats& s = result.localization;
    ++s.samples;
    s.mean_xy_m += (exy - s.mean_xy_m) / s.samples;
    s.mean_yaw_rad += (eyaw - s.mean_yaw_rad) / s.samples;
    s.max_xy_m = std::max(s.max_xy_m, exy);
    s.max_yaw_rad = std::max(s.max_yaw_rad, eyaw);
  }

  // The robot's own velocity along the line to the nearest moving obstacle (its forward speed for
  // a static contact): what it contributed to the impact.
  double speed_toward_contact(bool dynamic) const {
    const Pose2 p = sim.pose();
    const double v = sim.velocity().v;
    if (!dynamic) return v;
    double best = kInf, toward = v;
    for (const Pose2& o : sim.dynamic_obstacle_poses()) {
      const Vec2 d = o.position() - p.position();
      const double n = d.norm();
      if (n < best && n > 1e-9) {
        best = n;
        toward = v * (std::cos(p.yaw) * d.x() + std::sin(p.yaw) * d.y()) / n;
      }
    }
    return toward;
  }

  void note_collisions() {
    const int dynamic = sim.dynamic_collisions();
    const int total = sim.collisions();
    while (static_cast<int>(result.collision_events.size()) < total) {
      const bool is_dynamic = dynamic > seen_dynamic_collisions;
      if (is_dynamic) ++seen_dynamic_collisions;
      result.collision_events.push_back({sim.time(), sim.pose(), is_dynamic, speed_toward_contact(is_dynamic)});
    }
  }

  void record(double t) {
    // The robot's own recent track (estimated pose), for a recovery that drives back along it.
    constexpr double kTrackSpacingM = 0.02;
    constexpr std::size_t kTrackPoints = 200;
    const Vec2 e = sim.estimated_pose().position();
    if (recent_track.empty() || (e - recent_track.back()).norm() >= kTrackSpacingM) {
      if (recent_track.size() >= 2 * kTrackPoints) recent_track.erase(recent_track.begin(), recent_track.begin() + kTrackPoints);
      recent_track.push_back(e);
    }
    const Vec2 p = sim.pose().position();
    if ((p - result.trajectory.back()).norm() >= config.loop.trajectory_spacing_m) result.trajectory.push_back(p);
    if (t + 1e-9 >= next_timeline) {
      result.timeline.push_back({t, sim.distance_travelled(), area.tracked_rate()});
      next_timeline += config.loop.timeline_period_s;
    }
  }

  // Exploration is over: records its metrics and why it ended, then either drives home or stops.
  void end_exploration(EndReason reason) {
    result.end_reason = reason;
    result.time_s = sim.time();
    result.distance_m = sim.distance_travelled();
    result.exploration_rate = area.tracked_rate();
    result.map_accuracy = map_accuracy(mapper->grid(), truth);
    result.completed = explored_as_far_as_it_can(reason) && result.exploration_rate >= config.loop.completion_min_rate;
    record_remaining_frontiers();
    result.missed_patches = area.missed_patches(mapper->grid());
    result.end_explanation = explain_end();
    if (config.loop.return_to_start && reason != EndReason::TimeLimit) {
      start_return();
      return;
    }
    stop();
  }

  // The end of the run, after exploration (and the return, if any).
  void stop() {
    done = true;
    command = {};
    result.collisions = sim.collisions();
    if (result.return_home.attempted) {
      result.return_home.time_s = sim.time() - result.time_s;
      result.return_home.distance_m = sim.distance_travelled() - result.distance_m;
    }
    if (result.timeline.empty() || result.timeline.back().t_s < sim.time())
      result.timeline.push_back({sim.time(), sim.distance_travelled(), area.tracked_rate()});
    result.trajectory.push_back(sim.pose().position());
  }

  void start_return() {
    returning = true;
    result.return_home.attempted = true;
    if (goal) drop_goal();
    force_select = false;
    goal = Goal{home.position(), 0.0, sim.time(), kInf, sim.time(), 0};
    make_plan(sim.time());
  }

  void end_return(bool reached) {
    result.return_home.reached = reached;
    stop();
  }

  // Every frontier on the final map, with why it was left: a fresh detection (the last one may be
  // a few seconds old), the clusters the detector's filters drop, and — in a world with moving
  // obstacles — whether clearing what they left behind would open a path.
  void record_remaining_frontiers() {
    refresh_costmap();
    frontiers = detector.detect(mapper->grid(), costmap, sim.estimated_pose());
    std::vector<RemainingFrontier>& out = result.remaining_frontiers;
    out.clear();
    for (const Frontier& f : frontiers) {
      FrontierFate fate = f.reachable() ? FrontierFate::NotChosen : FrontierFate::NoPath;
      if (const BlacklistEntry* b = active_entry(f))
        fate = b->delayed_until > -kInf ? FrontierFate::DelayedByMovingObstacle : b->reason;
      out.push_back({f.centroid, f.goal, f.length_m, static_cast<int>(f.cells.size()), fate});
    }
    if (config.sim.obstacles.count > 0) mark_blocked_by_moving_obstacles(out);

    FrontierConfig unfiltered = config.frontier;
    unfiltered.min_size_m = 0.0;
    unfiltered.max_wall_contact_fraction = 1.0;
    FrontierDetector all(unfiltered);
    for (const Frontier& c : all.cluster(mapper->grid())) {
      const bool kept = std::any_of(frontiers.begin(), frontiers.end(), [&](const Frontier& f) {
        return f.cells.size() == c.cells.size() && f.cells.front() == c.cells.front();
      });
      if (kept) continue;
      const FrontierFate fate =
          c.length_m < config.frontier.min_size_m ? FrontierFate::BelowMinimumSize : FrontierFate::WallInterior;
      out.push_back({c.centroid, std::nullopt, c.length_m, static_cast<int>(c.cells.size()), fate});
    }
  }

  // The simulator knows the world: a frontier without a path that gets one on the robot's map with
  // its phantom obstacles (occupied there, free in the world) cleared was blocked by what moved.
  void mark_blocked_by_moving_obstacles(std::vector<RemainingFrontier>& out) {
    const bool any =
        std::any_of(out.begin(), out.end(), [](const RemainingFrontier& r) { return r.fate == FrontierFate::NoPath; });
    if (!any) return;
    OccupancyGrid cleared = mapper->grid();
    for (std::size_t i = 0; i < cleared.data.size(); ++i)
      if (cleared.state(cleared.geometry.cell(i)) == CellState::Occupied &&
          truth.state(truth.geometry.cell(i)) == CellState::Free)
        cleared.data[i] = 0;
    const Costmap cleared_costmap = inflate(cleared, config.inflation);
    FrontierDetector probe(config.frontier);
    const std::vector<Frontier> opened = probe.detect(cleared, cleared_costmap, sim.estimated_pose());
    for (RemainingFrontier& r : out) {
      if (r.fate != FrontierFate::NoPath) continue;
      for (const Frontier& f : opened)
        if (f.reachable() && (f.centroid - r.centroid).norm() < config.loop.goal_match_radius_m) {
          r.fate = FrontierFate::BlockedByMovingObstacle;
          break;
        }
    }
  }

  std::string explain_end() const {
    int candidates_left = 0, given_up = 0, no_path = 0;
    for (const RemainingFrontier& f : result.remaining_frontiers) {
      if (f.fate == FrontierFate::BelowMinimumSize || f.fate == FrontierFate::WallInterior) continue;
      ++candidates_left;
      if (f.fate == FrontierFate::GivenUpStalled || f.fate == FrontierFate::GivenUpUnobservable ||
          f.fate == FrontierFate::GivenUpNoPath)
        ++given_up;
      if (f.fate == FrontierFate::NoPath || f.fate == FrontierFate::BlockedByMovingObstacle) ++no_path;
    }
    std::ostringstream os;
    os.precision(4);
    switch (result.end_reason) {
      case EndReason::NoFrontiers: os << "No frontier was left on the robot's map"; break;
      case EndReason::UnreachableFrontiers:
        os << candidates_left << " frontier(s) were left and none had a path on the robot's costmap";
        break;
      case EndReason::UnobservableFrontiers:
        os << candidates_left << " frontier(s) were left; each one with a path was reached and stayed (unobservable)";
        break;
      case EndReason::GoalsExhausted:
        os << candidates_left << " frontier(s) were left; " << given_up
           << " had been given up on (stalled, no path or unobservable), " << no_path << " had no path";
        break;
      case EndReason::TimeLimit:
        os << "The time limit of " << result.time_limit_s << " s ran out with " << candidates_left
           << " frontier(s) left";
        break;
      case EndReason::Running: break;
    }
    os << ". The ground truth: " << result.exploration_rate << " % of the explorable area is known free";
    if (!result.missed_patches.empty()) {
      const MissedTotals missed = missed_totals(result.missed_patches);
      const MissedPatch& largest = result.missed_patches.front();
      os << " (of the rest, " << missed.unknown_m2 << " m2 unseen and " << missed.marked_occupied_m2
         << " m2 marked occupied, in " << result.missed_patches.size() << " patch(es); the largest, "
         << largest.area_m2 << " m2, around (" << largest.centroid.x() << ", " << largest.centroid.y() << "))";
    }
    if (explored_as_far_as_it_can(result.end_reason))
      os << (result.completed ? ", at least " : ", below ") << config.loop.completion_min_rate
         << " %, so the run " << (result.completed ? "is" : "is not") << " completed";
    else
      os << "; the run is not completed";
    os << ".";
    return os.str();
  }

  // No selectable frontier is left, yet a delayed goal is due back (wait for it: patience bounds
  // that), or a frontier is reachable once the cells that may hold something moving are cleared
  // (a corridor an obstacle stands in: wait up to loop.moving_obstacle_wait_s per stretch).
  bool waiting_for_moving_obstacles(double t, bool delays_pending) {
    const bool moving = !delays_pending && frontier_behind_something_moving();
    if (!delays_pending && !moving) {
      stop_waiting(t);
      return false;
    }
    if (waiting_since < 0.0) waiting_since = t;
    return delays_pending || t - waiting_since < config.loop.moving_obstacle_wait_s;
  }

  void stop_waiting(double t) {
    if (waiting_since < 0.0) return;
    result.moving_obstacle_wait_s += t - waiting_since;
    waiting_since = -1.0;
  }

  // Before the map is called complete: the marks of small objects it could not confirm go back
  // to what they were, once per cell; if that opens a frontier, exploration goes on.
  bool look_again_at_unchecked_marks() {
    if (!set_back(eraser.take_back_unchecked(mapper->grid()))) return false;
    no_frontier_since = -1.0;
    force_select = true;
    return true;
  }

  // No selectable frontier is left: why (see EndReason)? A frontier with a path whose last give-up
  // was "reached, yet it stayed" has been looked at from its goal: nothing is left to do there.
  EndReason why_no_frontier() const {
    bool reachable_left = false, unresolved_left = false;
    for (const Frontier& f : frontiers) {
      if (!f.reachable()) continue;
      reachable_left = true;
      const BlacklistEntry* entry = active_entry(f);
      unresolved_left = unresolved_left || entry == nullptr || entry->reason != FrontierFate::GivenUpUnobservable;
    }
    if (unresolved_left) return EndReason::GoalsExhausted;
    if (reachable_left) return EndReason::UnobservableFrontiers;
    return frontiers.empty() ? EndReason::NoFrontiers : EndReason::UnreachableFrontiers;
  }

  static bool explored_as_far_as_it_can(EndReason reason) {
    return reason == EndReason::NoFrontiers || reason == EndReason::UnreachableFrontiers ||
           reason == EndReason::UnobservableFrontiers;
  }

  // The map with the cells that may hold something moving (MovedObstacleEraser::
  // possibly_moving_cells) cleared, and its costmap; false when no such cell is on the map.
  bool without_moving_marks(OccupancyGrid& cleared, Costmap& what_if) {
    return without_marks(eraser.possibly_moving_cells(mapper->grid(), sim.time()), cleared, what_if);
  }

  // The same with `marks` (row-major cells) cleared; false when there are none.
  bool without_marks(const std::vector<std::size_t>& marks, OccupancyGrid& cleared, Costmap& what_if) {
    if (marks.empty()) return false;
    refresh_costmap();
    cleared = mapper->grid();
    CellRect region;
    for (const std::size_t i : marks) {
      cleared.data[i] = OccupancyGrid::kFree;
      const Cell c = cleared.geometry.cell(i);
      region = region.united({c.x, c.y, c.x + 1, c.y + 1});
    }
    what_if = costmap;
    inflater.inflate_region(cleared, region, what_if);
    return true;
  }

  // Whether a frontier not given up on would be reachable without the marks of what moves.
  bool frontier_behind_something_moving() {
    OccupancyGrid cleared;
    Costmap what_if;
    if (!without_moving_marks(cleared, what_if)) return false;
    FrontierDetector probe(config.frontier);
    for (const Frontier& f : probe.detect(cleared, what_if, sim.estimated_pose()))
      if (f.reachable() && !blacklisted(f)) return true;
    return false;
  }

  // Whether a goal given up for `reason` is blocked by what may move: no path on the costmap, but
  // one once those cells are cleared; or no progress with such a cell within 1.5 m of the robot.
  bool blocked_by_something_moving(FrontierFate reason, const Vec2& point) {
    if (reason != FrontierFate::GivenUpNoPath && reason != FrontierFate::GivenUpStalled) return false;
    if (reason == FrontierFate::GivenUpStalled) {  // stalled beside something that may move
      constexpr double kNearM = 1.5;
      const Vec2 robot = sim.estimated_pose().position();
      const OccupancyGrid& map = mapper->grid();
      for (const std::size_t i : eraser.possibly_moving_cells(map, sim.time()))
        if ((map.geometry.center(map.geometry.cell(i)) - robot).norm() < kNearM) return true;
      return false;
    }
    return way_open_without(eraser.possibly_moving_cells(mapper->grid(), sim.time()), point);
  }

  // Whether the way to `point` is open but for the marks of tracks seen moving (not merely cells
  // that turned occupied recently): something that moves is in the way now, however long it has
  // been there (an obstacle pacing across the one corridor to the goal), so patience does not run out.
  bool blocked_by_a_moving_track(FrontierFate reason, const Vec2& point) {
    return reason == FrontierFate::GivenUpNoPath && way_open_without(eraser.moving_mark_cells(mapper->grid()), point);
  }

  // Whether the planner finds a way to `point` once `marks` (row-major cells; none: false) are cleared.
  bool way_open_without(const std::vector<std::size_t>& marks, const Vec2& point) {
    OccupancyGrid cleared;
    Costmap what_if;
    if (!without_marks(marks, cleared, what_if)) return false;
    planner.plan(what_if, sim.estimated_pose().position(), point, what_if_plan);
    return what_if_plan.ok();
  }

  void give_up_goal(FrontierFate reason) {
    if (returning) {
      end_return(false);
      return;
    }
    const double t = sim.time();
    const double r2 = config.loop.blacklist_radius_m * config.loop.blacklist_radius_m;
    auto entry = std::find_if(blacklist.begin(), blacklist.end(),
                              [&](const BlacklistEntry& b) { return (b.point - goal->point).squaredNorm() < r2; });
    if (entry == blacklist.end()) {
      blacklist.push_back({goal->point, 0, true, reason});
      entry = blacklist.end() - 1;
    }
    // Something moving may be what blocks the way: wait for it instead of striking.
    // A run of delays: each give-up within two delay periods of the last delay's end continues it.
    const bool new_run = t - std::max(entry->delayed_until, entry->last_delay_end) > 2.0 * config.loop.moving_obstacle_delay_s;
    if (new_run) entry->first_delay = -kInf;
    const bool patient = entry->first_delay == -kInf || t - entry->first_delay < config.loop.moving_obstacle_patience_s;
    // Within the patience anything that may be moving excuses the give-up; past it, only a track
    // seen moving. (The tracks' marks are a subset of what may be moving, so within the patience
    // the second test could add nothing: a way open with fewer cells cleared is open with more.)
    const bool delay = patient ? blocked_by_something_moving(reason, goal->point)
                               : blocked_by_a_moving_track(reason, goal->point);
    result.give_ups.push_back({t, goal->point, sim.pose().position(), reason, delay});
    entry->active = true;
    entry->reason = reason;
    if (delay) {
      if (entry->first_delay == -kInf) entry->first_delay = t;
      entry->delayed_until = t + config.loop.moving_obstacle_delay_s;
    } else {
      ++entry->strikes;
      entry->delayed_until = -kInf;
    }
    result.blacklist_points.push_back(goal->point);
    ++result.blacklisted;
    drop_goal();
  }

  void drop_goal() {
    goal.reset();
    controller->reset();
    plan.clear();
    plan_result.cells.clear();
    mode = Mode::Idle;
    force_select = true;
  }

  void adopt(const Frontier& f, double h, double t) {
    goal = Goal{*f.goal, h, t, kInf, t, 0};
    ++result.goals;
    result.goal_points.push_back(*f.goal);
    make_plan(t);
  }

  void make_plan(double t) {
    planner.plan(costmap, sim.estimated_pose().position(), goal->point, plan_result);
    ++result.replans;
    last_plan_time = t;
    blocked_since = -1.0;
    if (plan_result.status == PlanResult::Status::StartBlocked) {
      // The robot sits where the map now says lethal (a fresh obstacle next to it): back away first.
      start_recovery(true);
      return;
    }
    if (plan_result.status == PlanResult::Status::GoalBlocked) {
      // The map grew and the goal point now lies in the inflated band of a wall just seen: the
      // frontier is still fine, its goal point is stale. Re-detect instead of blacklisting.
      if (returning) {
        end_return(false);
        return;
      }
      drop_goal();
      return;
    }
    if (!plan_result.ok()) {
      give_up_goal(FrontierFate::GivenUpNoPath);  // no path: unreachable
      return;
    }
    plan = simplify_path(plan_result.path, costmap, kSimplifyCostLimit);
    controller->set_path(plan);
    goal->best_remaining = path_length(plan);
    mode = Mode::Following;
  }

  void start_recovery(bool start_blocked = false) {
    // A recovery that begins where the last one began finds the robot where that one left it: what
    // it tried has been tried there. The first repeat goes straight to the last resort's escape,
    // the next ones to its retrace (back along the robot's own track), where that is on.
    constexpr double kSamePlaceM = 0.01;
    const Vec2 here = sim.estimated_pose().position();
    const bool again = config.loop.escape && config.loop.escape_repeated_stall && last_recovery_start &&
                       (here - *last_recovery_start).norm() < kSamePlaceM;
    last_recovery_start = here;
    repeats_here = again ? repeats_here + 1 : 0;
    if (again) recovery.reset_to_last_resort(static_cast<std::size_t>(repeats_here - 1));
    else recovery.reset();
    result.recovery_events.push_back(
        {sim.time(), sim.pose().position(), start_blocked, again ? recovery.current_name() : std::string()});
    recovery.set_path(start_blocked ? Path{} : plan);
    recovery.set_track(recent_track);
    ++result.recoveries;
    mode = Mode::Recovering;
  }

  // Detect, select, and decide whether to keep, replace or give up the current goal.
  void select_goal(double t) {
    refresh_costmap();
    ++result.selections;
    const Pose2 pose = sim.estimated_pose();
    frontiers = detector.detect(clusters.frontiers(), costmap, pose);
    const bool delays_pending = release_delayed(t);
    candidates.clear();
    for (const Frontier& f : frontiers)
      if (f.reachable() && !blacklisted(f)) candidates.push_back(f);

    const SelectionContext context{costmap, pose, &detector.path_distances()};
    const Selection selection = selector->select(candidates, context);
    if (!selection.chosen) {
      if (goal) drop_goal();
      force_select = false;
      if (pardon_blacklisted()) {
        force_select = true;  // retry what was given up on, before calling the map complete
        return;
      }
      if (no_frontier_since < 0.0) no_frontier_since = t;
      if (t - no_frontier_since < config.loop.termination_confirm_s) return;
      if (waiting_for_moving_obstacles(t, delays_pending)) return;
      if (look_again_at_unchecked_marks()) return;
      end_exploration(why_no_frontier());
      return;
    }
    no_frontier_since = -1.0;
    stop_waiting(t);
    const std::size_t best = *selection.chosen;
    const double best_h = selection.scores[best].h;
    if (!goal) {
      adopt(candidates[best], best_h, t);
      return;
    }

    // Which candidate is the current goal's frontier now (goal points drift as the map grows)?
    std::optional<std::size_t> current;
    double nearest = config.loop.goal_match_radius_m;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const double d = (*candidates[i].goal - goal->point).norm();
      if (d < nearest) {
        nearest = d;
        current = i;
      }
    }
    if (goal_reached) {
      goal_reached = false;
      if (current) {
        // Reached, yet the frontier persists (it cannot be seen from its goal): give it up.
        give_up_goal(FrontierFate::GivenUpUnobservable);
        return;
      }
    }
    if (!current) {  // the frontier vanished: explored, not failed
      adopt(candidates[best], best_h, t);
      return;
    }
    const double current_h = selection.scores[*current].h;
    const double margin = std::max(config.loop.hysteresis * std::abs(current_h), config.loop.hysteresis_abs);
    if (*current != best && t - goal->since >= config.loop.min_goal_time_s && best_h < current_h - margin &&
        !recently_preempted(*candidates[best].goal, t)) {
      preempted.push_back({goal->point, t});
      adopt(candidates[best], best_h, t);  // preempted: a better goal, never blacklisted
      return;
    }
    goal->h = current_h;
    const Vec2 moved_to = *candidates[*current].goal;
    if ((moved_to - goal->point).norm() > config.loop.goal_moved_m) {
      goal->point = moved_to;
      if (mode != Mode::Recovering) make_plan(t);
    }
  }

  void check_plan(double t) {
    if (mode != Mode::Following || !goal) return;
    const bool blocked = path_blocked(plan_result.cells, costmap);
    if (blocked || t - last_plan_time >= config.loop.replan_period_s) make_plan(t);
  }

  // The command for this control period, through the shield against moving obstacles (unless the
  // controller shields its own), then the stopping guard.
  void control(double t) {
    choose_command(t);
    if (done) return;
    shield_command();
    make_room();
    guard_stopping();
  }

  // A robot that stands (or turns on the spot) with a tracked blob right against it drives straight
  // away from it, where the costmap allows, until there is loop.make_room_gap_m of room: an
  // obstacle that bounces between it and a wall otherwise touches it every half second.
  void make_room() {
    constexpr double kStandingV = 0.05;
    if (!config.loop.make_room || !eraser.saw_motion() || std::abs(command.v) > kStandingV) return;
    const Pose2 pose = sim.estimated_pose();
    for (const Twist& away : room_making_commands(pose, shield.tracker().tracks(), shield.config().robot_radius,
                                                  config.loop.make_room_gap_m, config.loop.make_room_speed)) {
      if (!sweeps_clear(pose, away)) continue;
      command = away;
      ++result.make_room_moves;
      return;
    }
  }

  // The robot cannot stop at once: turning at 1.5 rad/s it coasts 0.35 rad after a stop command,
  // which no controller's own check (of its command, from the pose) covers. A command passes only
  // where one control period of it and then braking at the limits keeps the box off the costmap's
  // lethal cells (CollisionChecker::stopping_collides); else the robot brakes now, on the stop
  // the previous period's check found clear.
  void guard_stopping() {
    if (!config.loop.stopping_guard || (command.v == 0.0 && command.omega == 0.0)) return;
    const RobotDescription& robot = config.sim.robot;
    if (static_check.stopping_collides(costmap, sim.estimated_pose(), sim.velocity(), command, dt,
                                       1.0 / config.sim.physics_hz, robot.max_accel_v, robot.max_accel_omega)) {
      command = {};
      ++result.stopping_guard_interventions;
    }
  }

  void shield_command() {
    if (mode == Mode::Following && controller->shields_itself()) return;
    const Pose2 pose = sim.estimated_pose();
    const Twist dodge = shield.filter(command, pose);
    if (!shield.intervened()) return;
    // The shield sees walls only as lidar points around a disc: its command must also pass the
    // costmap check every other command passes, or the robot stops.
    if (sweeps_clear(pose, dodge)) {
      command = dodge;
      ++result.shield_interventions;
    } else if (!sweeps_clear(pose, command)) {
      command = {};
    }
  }

  // The costmap check of a command the loop itself puts in (the shield's dodge, making room): held
  // from `pose` for 1 s, at most 0.3 m, the box meets no lethal cell.
  bool sweeps_clear(const Pose2& pose, const Twist& c) const {
    constexpr double kCheckS = 1.0, kCheckM = 0.3;
    return !static_check.trajectory_collides(costmap, pose, c, kCheckS, kCheckM);
  }

  void choose_command(double t) {
    const ControlInput in{sim.estimated_pose(), sim.velocity(), &costmap, &sim.last_scan(), dt, t};
    command = {};
    if (mode == Mode::Facing) {
      face_start_yaw();
      return;
    }
    if (mode == Mode::Recovering) {
      const RecoveryOutput out = recovery.update(in);
      command = out.command;
      if (out.status != RecoveryOutput::Status::Running) {
        mode = Mode::Idle;
        if (goal) make_plan(t);
      }
      return;
    }
    if (mode != Mode::Following || !goal) return;
    const ControlOutput out = controller->compute(in);
    command = out.command;
    switch (out.status) {
      case ControlOutput::Status::GoalReached:
        command = {};
        mode = returning ? Mode::Facing : Mode::Idle;
        goal_reached = !returning;
        force_select = !returning;
        return;
      case ControlOutput::Status::Blocked:
        if (blocked_since < 0.0) blocked_since = t;
        if (t - last_plan_time >= 1.0) make_plan(t);
        break;
      case ControlOutput::Status::Running:
        blocked_since = -1.0;
        break;
    }
    if (!goal || mode != Mode::Following) return;
    const double remaining = remaining_length(plan, sim.estimated_pose().position());
    if (remaining < goal->best_remaining - config.loop.progress_distance_m) {
      goal->best_remaining = remaining;
      goal->last_progress = t;
    }
    if (t - goal->last_progress >= config.loop.progress_timeout_s) {
      if (goal->recoveries >= config.loop.max_recoveries) {
        give_up_goal(FrontierFate::GivenUpStalled);
        return;
      }
      ++goal->recoveries;
      goal->last_progress = t;
      start_recovery();
    }
  }

  // At home: turns in place (braking to end on it) to the start pose's yaw, then the run ends.
  void face_start_yaw() {
    constexpr double kFacedRad = 0.05;
    const double error = wrap_angle(home.yaw - sim.estimated_pose().yaw);
    if (std::abs(error) < kFacedRad) {
      end_return(true);
      return;
    }
    const RobotDescription& robot = config.sim.robot;
    const double w = std::min(0.5 * robot.max_omega, std::sqrt(2.0 * 0.5 * robot.max_accel_omega * std::abs(error)));
    command = {0.0, std::copysign(w, error)};
  }

  bool tick() {
    if (done) return false;
    for (int k = 0; k < steps_per_tick; ++k) {
      sim.step(command);
      if (sim.scan_ready()) integrate_scan();
      note_collisions();
    }
    if (!returning) note_localization();
    const double t = sim.time();
    record(t);
    if (t + 1e-9 >= next_map_update) {
      take_back_moved_obstacles(t);
      refresh_costmap();
      check_plan(t);
      next_map_update = t + config.loop.map_update_period_s;
    }
    if (!returning && (force_select || t + 1e-9 >= next_reselect)) {
      force_select = false;
      select_goal(t);
      next_reselect = t + config.loop.reselect_period_s;
      if (done) return false;
    }
    control(t);
    if (done) return false;
    if (t + 1e-9 >= result.time_limit_s) {
      if (returning) end_return(false);
      else end_exploration(EndReason::TimeLimit);
      return false;
    }
    return true;
  }
};

ExplorationTrial::ExplorationTrial(const OccupancyGrid& ground_truth, const ExplorationConfig& config,
                                   const Pose2& start, std::uint64_t seed, std::unique_ptr<Controller> controller,
                                   std::unique_ptr<FrontierSelector> selector)
    : impl_(std::make_unique<Impl>(ground_truth, config, start, seed, std::move(controller), std::move(selector))) {}

ExplorationTrial::~ExplorationTrial() = default;

bool ExplorationTrial::tick() { return impl_->tick(); }

const TrialResult& ExplorationTrial::run(const std::function<void(const ExplorationTrial&)>& on_tick) {
  while (impl_->tick())
    if (on_tick) on_tick(*this);
  if (on_tick) on_tick(*this);
  return impl_->result;
}

bool ExplorationTrial::finished() const { return impl_->done; }
const TrialResult& ExplorationTrial::result() const { return impl_->result; }
double ExplorationTrial::time() const { return impl_->sim.time(); }
Pose2 ExplorationTrial::pose() const { return impl_->sim.pose(); }
Pose2 ExplorationTrial::estimated_pose() const { return impl_->sim.estimated_pose(); }
double ExplorationTrial::distance() const { return impl_->sim.distance_travelled(); }
double ExplorationTrial::exploration_rate() const { return impl_->area.tracked_rate(); }
const OccupancyGrid& ExplorationTrial::ground_truth() const { return impl_->truth; }
const OccupancyGrid& ExplorationTrial::explored() const { return impl_->mapper->grid(); }
const Costmap& ExplorationTrial::costmap() const { return impl_->costmap; }
const std::vector<std::uint8_t>& ExplorationTrial::explorable_mask() const { return impl_->area.mask(); }
const std::vector<Frontier>& ExplorationTrial::frontiers() const { return impl_->frontiers; }
std::optional<Vec2> ExplorationTrial::goal() const {
  return impl_->goal ? std::optional<Vec2>(impl_->goal->point) : std::nullopt;
}
const Path& ExplorationTrial::plan() const { return impl_->plan; }
std::vector<Pose2> ExplorationTrial::dynamic_obstacles() const { return impl_->sim.dynamic_obstacle_poses(); }
const ExplorationConfig& ExplorationTrial::config() const { return impl_->config; }

const char* to_string(EndReason reason) {
  switch (reason) {
    case EndReason::NoFrontiers: return "no_frontiers";
    case EndReason::UnreachableFrontiers: return "unreachable_frontiers";
    case EndReason::GoalsExhausted: return "goals_exhausted";
    case EndReason::UnobservableFrontiers: return "unobservable_frontiers";
    case EndReason::TimeLimit: return "time_limit";
    case EndReason::Running: break;
  }
  return "running";
}

const char* to_string(FrontierFate fate) {
  switch (fate) {
    case FrontierFate::NotChosen: return "not_chosen";
    case FrontierFate::NoPath: return "no_path";
    case FrontierFate::BlockedByMovingObstacle: return "blocked_by_moving_obstacle";
    case FrontierFate::GivenUpNoPath: return "given_up_no_path";
    case FrontierFate::GivenUpStalled: return "given_up_stalled";
    case FrontierFate::GivenUpUnobservable: return "given_up_unobservable";
    case FrontierFate::DelayedByMovingObstacle: return "delayed_by_moving_obstacle";
    case FrontierFate::BelowMinimumSize: return "below_minimum_size";
    case FrontierFate::WallInterior: return "wall_interior";
  }
  return "unknown";
}

MapAccuracy map_accuracy(const OccupancyGrid& map, const OccupancyGrid& ground_truth) {
  require(map.geometry.width == ground_truth.geometry.width && map.geometry.height == ground_truth.geometry.height,
          "map_accuracy.map", "the ground truth's size", map.geometry.width);
  MapAccuracy a;
  long long free_compared = 0, free_agree = 0, occ_compared = 0, occ_agree = 0;
  for (std::size_t i = 0; i < map.data.size(); ++i) {
    const CellState mine = map.state(map.geometry.cell(i));
    if (mine == CellState::Unknown) continue;
    ++a.known_cells;
    const CellState real = ground_truth.state(ground_truth.geometry.cell(i));
    if (real == CellState::Unknown) continue;
    const bool agree = mine == real;
    if (mine == CellState::Free) {
      ++free_compared;
      free_agree += agree;
    } else {
      ++occ_compared;
      occ_agree += agree;
    }
  }
  a.compared_cells = free_compared + occ_compared;
  a.agreeing_cells = free_agree + occ_agree;
  const auto pct = [](long long n, long long d) { return d > 0 ? 100.0 * static_cast<double>(n) / static_cast<double>(d) : 0.0; };
  a.agreement_pct = pct(a.agreeing_cells, a.compared_cells);
  a.free_agreement_pct = pct(free_agree, free_compared);
  a.occupied_agreement_pct = pct(occ_agree, occ_compared);
  return a;
}

Pose2 default_start_pose(const OccupancyGrid& ground_truth, const ExplorationConfig& config, std::uint64_t seed) {
  Rng rng = Rng::derive(seed, 0x57A27);
  // Clearance beyond the footprint: the planner's inscribed radius exceeds the disc slightly.
  const double clearance = std::max(0.1, config.inflation.inscribed_radius - config.sim.robot.circumscribed_radius() + 0.1);
  return random_start_pose(ground_truth, config.sim.robot, rng, clearance, config.sim.treat_unknown_as_solid);
}

}  // namespace fhdrl
