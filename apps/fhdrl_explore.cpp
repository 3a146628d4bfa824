// fhdrl_explore: one autonomous exploration trial on a map, with its summary, timeline and pictures.
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/pose_text.hpp>
#include <fhdrl/exploration/controller_factory.hpp>
#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/exploration/trial_report.hpp>
#include <fhdrl/io/atomic_folder.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>
#include <fhdrl/viz/map_image.hpp>
#include <fhdrl/viz/trajectory_figure.hpp>

#include "app_common.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

namespace {

// One line, redrawn in place, only on a terminal.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled), start_(Clock::now()), last_(start_) {}
  void update(const fhdrl::ExplorationTrial& trial, bool force = false) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double rate = trial.exploration_rate();
    const int filled = static_cast<int>(rate / 100.0 * 30.0 + 0.5);
    std::fprintf(stderr, "\r[%-30s] %5.1f%% explored  sim %7.1f s  real-time x%-7.0f", std::string(filled, '#').c_str(),
                 rate, trial.time(), wall > 0 ? trial.time() / wall : 0.0);
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  Clock::time_point start_, last_;
};

fhdrl::TrajectoryFigure figure_of(const fhdrl::ExplorationTrial& trial, bool live) {
  fhdrl::TrajectoryFigure f;
  f.ground_truth = &trial.ground_truth();
  f.explored = &trial.explored();
  f.trajectory = &trial.result().trajectory;
  f.goals = &trial.result().goal_points;
  f.blacklisted = &trial.result().blacklist_points;
  for (const fhdrl::CollisionEvent& e : trial.result().collision_events) f.collisions.push_back(e.pose.position());
  for (const fhdrl::RecoveryEvent& e : trial.result().recovery_events) f.stalls.push_back(e.robot);
  for (const fhdrl::RemainingFrontier& r : trial.result().remaining_frontiers)
    if (r.fate != fhdrl::FrontierFate::BelowMinimumSize && r.fate != fhdrl::FrontierFate::WallInterior)
      f.frontiers_left.push_back(r.centroid);
  f.robot = trial.pose();
  if (trial.finished()) f.explorable = &trial.explorable_mask();
  if (live) {
    f.plan = &trial.plan();
    f.frontiers = &trial.frontiers();
    f.obstacles = trial.dynamic_obstacles();
  }
  std::ostringstream caption;
  caption.precision(1);
  caption << std::fixed << "t " << trial.time() << " s   " << trial.exploration_rate()
          << " % explored";
  if (trial.finished())
    caption << "   " << fhdrl::to_string(trial.result().end_reason)
            << (trial.result().completed ? " (completed)" : " (not completed)");
  f.caption = caption.str();
  return f;
}

const char* kDescription =
    "Runs one autonomous exploration trial in simulation: a Turtlebot3 waffle_pi with a 360-beam lidar\n"
    "builds its own map (log-odds), detects frontiers, picks one with a selector, plans with A* on a\n"
    "Nav2-style costmap and drives there, until no reachable frontier is left.\n\n"
    "Selectors: fh (the FH-DRL paper: h = gamma*D + (1-gamma)*O), fh-as-coded (the authors' ROS 2 code),\n"
    "nf (nearest frontier by path), cfe (utility/cost), gdae (GDAE's heuristic without global goal),\n"
    "explore-lite (the ROS explore_lite cost), fh-path (the paper's h with path distance), gain (the\n"
    "unknown area the lidar would see, discounted by path), tour (the first stop of an open tour through\n"
    "every viewpoint worth a visit).\n\n"
    "Example:\n  fhdrl_explore --map data/maps/scenario3.yaml --selector nf --seed 2 --out out/nf_s3\n"
    "writes out/nf_s3/summary.json (metrics and every collision), timeline.csv and trajectory.png.\n"
    "A run is completed when no frontier it could reach is left on its own map and the ground truth\n"
    "agrees (loop.completion_min_rate of the explorable area known free); summary.json's why_it_ended\n"
    "lists every frontier left with its fate, the goals given up and where the robot stalled, and\n"
    "trajectory.png marks them (squares: frontiers left, triangles: stalls, crosses: given up; red: the\n"
    "explorable area not known free, which why_it_ended.missed_explorable lists by patch).\n\n"
    "Controllers: classical (A* + Regulated Pure Pursuit) or td3 (the trained policy; its goal mode\n"
    "carrot|frontier, safety filter and shield are in the td3_controller section of --config, see\n"
    "configs/default.yaml). A flag overrides the --config file only when it is given.";

struct Options {
  std::string map_path, controller = "classical", weights, config_path, start_text, out_dir, video_path;
  std::optional<std::string> selector, mapper;
  std::uint64_t seed = 1;
  std::optional<double> time_limit;
  std::optional<int> dynamic_obstacles;
  std::optional<std::string> localization_error, odometry_noise;
  bool return_home = false;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--map", o.map_path, "ROS map_server YAML of the ground-truth world [default: the shipped scenario2.yaml]");
  app.add_option("--selector", o.selector, "frontier selector: fh, fh-as-coded, nf, cfe, gdae, explore-lite, fh-path, gain, tour [default fh]");
  app.add_option("--controller", o.controller, "local controller: classical (regulated pure pursuit) or td3")
      ->capture_default_str();
  app.add_option("--weights", o.weights, "TD3 actor (safetensors) for --controller td3 [default: the shipped one]");
  fhdrl::app::add_seed_option(app, "--seed", o.seed, "seed of every random draw (start pose, obstacles, noise)");
  app.add_option("--start", o.start_text, "start pose X,Y,YAW (metres, radians, map frame) [default: drawn from the seed]");
  app.add_option("--config", o.config_path, "YAML overriding defaults (see configs/default.yaml)");
  app.add_option("--time-limit", o.time_limit, "simulated seconds before giving up, [default: max(10800, loop.time_limit_per_m2_s (20) x the explorable m²)]");
  app.add_option("--dynamic-obstacles", o.dynamic_obstacles, "number of moving obstacles [default 0]");
  app.add_flag("--return-home", o.return_home,
               "after exploring, drive back to the start pose (loop.return_to_start); its time and distance "
               "are reported apart, in summary.json's return_home");
  app.add_option("--localization-error", o.localization_error,
                 "M,DEG: bounds of the localization error (localization.error_xy_m in metres, error_yaw_rad "
                 "given in degrees) that the mapper, planner and controller see; 0,0 is off [default 0,0]");
  app.add_option("--odometry-noise", o.odometry_noise,
                 "T,R: turn odometry noise on (odometry.translation_stddev m/sqrt(m), rotation_stddev "
                 "rad/sqrt(rad)); without --localization-error the robot then dead-reckons on it");
  app.add_option("--mapper", o.mapper, "mapping backend: logodds or octomap [default logodds]");
  app.add_option("--out", o.out_dir,
                 "directory for summary.json, timeline.csv, trajectory.png and the robot's own map (map.yaml + "
                 "map.pgm, as map_saver writes it)");
  app.add_option("--video", o.video_path, "write the run as a video (.mp4 or .avi)");
}

// The config file first, then each flag that was given.
fhdrl::ExplorationConfig config_of(const Options& o) {
  fhdrl::ExplorationConfig config;
  if (!o.config_path.empty()) config = fhdrl::load_exploration_config(o.config_path);
  if (o.selector) config.selector = *o.selector;
  if (o.time_limit) {
    config.loop.time_limit_s = *o.time_limit;
  }
  if (o.dynamic_obstacles) config.sim.obstacles.count = *o.dynamic_obstacles;
  if (o.mapper) config.mapper = *o.mapper;
  if (o.return_home) config.loop.return_to_start = true;
  if (o.localization_error) {
    const auto [m, deg] = fhdrl::parse_number_pair(*o.localization_error, "--localization-error");
    config.sim.localization.error_xy_m = m;
    config.sim.localization.error_yaw_rad = deg * M_PI / 180.0;
  }
  if (o.odometry_noise) {
    const auto [t, r] = fhdrl::parse_number_pair(*o.odometry_noise, "--odometry-noise");
    config.sim.odometry.enabled = true;
    config.sim.odometry.translation_stddev = t;
    config.sim.odometry.rotation_stddev = r;
  }
  fhdrl::make_selector(config.selector, config.heuristic);  // names a bad selector before any work
  config.validate();
  return config;
}

// Runs the trial with the progress line and, when asked, one video frame per simulated second.
const fhdrl::TrialResult& run_trial(fhdrl::ExplorationTrial& trial, const std::string& video_path) {
  std::optional<fhdrl::VideoRecorder> video;
  if (!video_path.empty()) video.emplace(video_path, 10.0);
  ProgressLine progress(isatty(fileno(stderr)) != 0);
  double next_frame = 0.0;
  const fhdrl::TrialResult& result = trial.run([&](const fhdrl::ExplorationTrial& t) {
    progress.update(t);
    if (video && t.time() + 1e-9 >= next_frame) {
      video->add(fhdrl::render_trajectory(figure_of(t, true)));
      next_frame += 1.0;  // played at 10 fps
    }
  });
  progress.update(trial, true);
  progress.finish();
  if (video) video->close();
  return result;
}

// A --video inside --out is written into the set of outputs, so that it appears with them.
std::string video_target(const std::string& video, const std::optional<fhdrl::AtomicFolder>& out) {
  namespace fs = std::filesystem;
  if (video.empty() || !out) return video;
  const auto folder_of = [](const fs::path& p) {
    const fs::path n = fs::absolute(p).lexically_normal();
    return n.filename().empty() ? n.parent_path() : n;
  };
  const fs::path v = fs::absolute(video).lexically_normal();
  if (v.parent_path() != folder_of(out->target())) return video;
  return out->file(v.filename().string());
}

int explore(Options o) {
  const fhdrl::ExplorationConfig config = config_of(o);
  const fhdrl::ControllerKind kind = fhdrl::parse_controller_kind(o.controller, "--controller");
  if (o.map_path.empty()) o.map_path = fhdrl::app::shipped_map("scenario2.yaml");
  const fhdrl::LoadedMap map = fhdrl::load_map(o.map_path);
  const fhdrl::Pose2 start = o.start_text.empty() ? fhdrl::default_start_pose(map.grid, config, o.seed)
                                                  : fhdrl::parse_pose(o.start_text, "--start");
  if (kind == fhdrl::ControllerKind::Td3 && o.weights.empty()) o.weights = fhdrl::app::shipped_weights();
  fhdrl::ExplorationTrial trial(map.grid, config, start, o.seed, fhdrl::make_controller(kind, config, o.weights));

  // The outputs appear as a set when the trial has ended; a failed or killed run leaves none.
  std::optional<fhdrl::AtomicFolder> out;
  if (!o.out_dir.empty()) out.emplace(o.out_dir);
  const auto wall_start = std::chrono::steady_clock::now();
  const fhdrl::TrialResult& result = run_trial(trial, video_target(o.video_path, out));
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  const fhdrl::TrialInfo info{o.map_path, config.selector, o.controller, o.seed, start, wall_s};
  if (out) {
    fhdrl::write_trial_report(out->path(), result, info);
    fhdrl::write_png(fhdrl::render_trajectory(figure_of(trial, false)), out->file("trajectory.png"));
    fhdrl::save_map(trial.explored(), out->file("map.yaml"));  // the robot's own map, as map_saver writes it
    out->commit();
  }
  std::cout << fhdrl::summary_json(result, info);
  if (!o.out_dir.empty())
    std::cerr << "outputs in " << o.out_dir << "/ (summary.json, timeline.csv, trajectory.png, map.yaml + map.pgm)\n";
  return result.completed ? fhdrl::app::kExitOk : fhdrl::app::kExitTrialsFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{kDescription, "fhdrl_explore"};
  Options options;
  add_options(cli, options);
  return fhdrl::app::run(cli, argc, argv, [&] { return explore(options); });
}
