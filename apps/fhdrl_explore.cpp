// fhdrl_explore: one autonomous exploration trial on a map, with its summary, timeline and pictures.
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/pose_text.hpp>
#include <fhdrl/exploration/controller_factory.hpp>
#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/exploration/trial_report.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>
#include <fhdrl/viz/map_image.hpp>
#include <fhdrl/viz/trajectory_figure.hpp>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

namespace {

std::string default_map() {
  for (const char* dir : {FHDRL_DATA_DIR, FHDRL_INSTALLED_DATA_DIR}) {
    const std::string path = std::string(dir) + "/maps/scenario2.yaml";
    if (std::filesystem::exists(path)) return path;
  }
  return std::string(FHDRL_DATA_DIR) + "/maps/scenario2.yaml";
}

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
  f.robot = trial.pose();
  if (live) {
    f.plan = &trial.plan();
    f.frontiers = &trial.frontiers();
    f.obstacles = trial.dynamic_obstacles();
  }
  std::ostringstream caption;
  caption.precision(1);
  caption << std::fixed << "t " << trial.time() << " s   " << trial.exploration_rate()
          << " % explored";
  f.caption = caption.str();
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs one autonomous exploration trial in simulation: a Turtlebot3 waffle_pi with a 360-beam lidar\n"
      "builds its own map (log-odds), detects frontiers, picks one with a selector, plans with A* on a\n"
      "Nav2-style costmap and drives there, until no reachable frontier is left.\n\n"
      "Selectors: fh (the FH-DRL paper: h = gamma*D + (1-gamma)*O), fh-as-coded (the authors' ROS 2 code),\n"
      "nf (nearest frontier), cfe (utility/cost), gdae (GDAE's heuristic without global goal).\n\n"
      "Example:\n  fhdrl_explore --map data/maps/scenario3.yaml --selector nf --seed 2 --out out/nf_s3\n"
      "writes out/nf_s3/summary.json (metrics and every collision), timeline.csv and trajectory.png.\n\n"
      "Controllers: classical (A* + Regulated Pure Pursuit) or td3 (the trained policy; its goal mode\n"
      "carrot|frontier and safety filter are in the td3_controller section of --config, see\n"
      "configs/default.yaml)."};
  std::string map_path = default_map();
  std::string selector = "fh";
  std::string controller = "classical";
  std::string weights;
  std::string config_path;
  std::string start_text;
  std::string out_dir;
  std::string video_path;
  std::uint64_t seed = 1;
  std::optional<double> time_limit;
  std::optional<int> dynamic_obstacles;
  std::string mapper;
  app.add_option("--map", map_path, "ROS map_server YAML of the ground-truth world")->capture_default_str();
  app.add_option("--selector", selector, "frontier selector: fh, fh-as-coded, nf, cfe, gdae")->capture_default_str();
  app.add_option("--controller", controller, "local controller: classical (regulated pure pursuit) or td3")
      ->capture_default_str();
  app.add_option("--weights", weights, "TD3 actor (safetensors) for --controller td3 [default: the shipped one]");
  app.add_option("--seed", seed, "seed of every random draw (start pose, obstacles, noise)")->capture_default_str();
  app.add_option("--start", start_text, "start pose X,Y,YAW (metres, radians, map frame) [default: drawn from the seed]");
  app.add_option("--config", config_path, "YAML overriding defaults (see configs/default.yaml)");
  app.add_option("--time-limit", time_limit, "simulated seconds before giving up [default 10800]");
  app.add_option("--dynamic-obstacles", dynamic_obstacles, "number of moving obstacles [default 0]");
  app.add_option("--mapper", mapper, "mapping backend: logodds or octomap [default logodds]");
  app.add_option("--out", out_dir, "directory for summary.json, timeline.csv, trajectory.png");
  app.add_option("--video", video_path, "write the run as a video (.mp4 or .avi)");
  CLI11_PARSE(app, argc, argv);

  try {
    fhdrl::ExplorationConfig config;
    if (!config_path.empty()) config = fhdrl::load_exploration_config(config_path);
    config.selector = selector;
    if (time_limit) config.loop.time_limit_s = *time_limit;
    if (dynamic_obstacles) config.sim.obstacles.count = *dynamic_obstacles;
    if (!mapper.empty()) config.mapper = mapper;
    fhdrl::make_selector(config.selector, config.heuristic);  // names a bad selector before any work
    config.validate();

    const fhdrl::LoadedMap map = fhdrl::load_map(map_path);
    fhdrl::Pose2 start;
    if (!start_text.empty()) {
      start = fhdrl::parse_pose(start_text, "--start");
    } else {
      start = fhdrl::default_start_pose(map.grid, config, seed);
    }
    if (controller == "td3" && weights.empty()) {
      // The shipped actor, wherever the app is run from: the source tree, else the installed data.
      weights = fhdrl::default_weights_path(FHDRL_DATA_DIR);
      const std::string installed = std::string(FHDRL_INSTALLED_DATA_DIR) + "/weights/td3_actor.safetensors";
      if (!std::filesystem::exists(weights) && std::filesystem::exists(installed)) weights = installed;
    }
    auto local_controller = fhdrl::make_controller(controller, config, weights);
    fhdrl::ExplorationTrial trial(map.grid, config, start, seed, std::move(local_controller));

    if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
    std::optional<fhdrl::VideoRecorder> video;
    if (!video_path.empty()) video.emplace(video_path, 10.0);
    ProgressLine progress(isatty(fileno(stderr)) != 0);
    double next_frame = 0.0;
    const auto wall_start = std::chrono::steady_clock::now();
    const fhdrl::TrialResult& result = trial.run([&](const fhdrl::ExplorationTrial& t) {
      progress.update(t);
      if (video && t.time() + 1e-9 >= next_frame) {
        video->add(fhdrl::render_trajectory(figure_of(t, true)));
        next_frame += 1.0;  // one frame per simulated second, played at 10 fps
      }
    });
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    progress.update(trial, true);
    progress.finish();

    fhdrl::TrialInfo info{map_path, selector, controller, seed, start, wall_s};
    if (video) video->close();
    if (!out_dir.empty()) {
      fhdrl::write_trial_report(out_dir, result, info);
      fhdrl::write_png(fhdrl::render_trajectory(figure_of(trial, false)), out_dir + "/trajectory.png");
    }
    std::cout << fhdrl::summary_json(result, info);
    if (!out_dir.empty()) std::cerr << "outputs in " << out_dir << "/ (summary.json, timeline.csv, trajectory.png)\n";
    return result.completed ? 0 : 2;
  } catch (const fhdrl::Error& e) {
    std::cerr << "fhdrl_explore: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "fhdrl_explore: unexpected error: " << e.what() << "\n";
    return 1;
  }
}
