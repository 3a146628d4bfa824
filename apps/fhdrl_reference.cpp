// fhdrl_reference: the full-knowledge reference tour of a map (an upper bound on the optimal
// watchman route from the trials' start), as JSON and a picture.
#include <fhdrl/benchmark/reference_tour.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/pose_text.hpp>
#include <fhdrl/exploration/exploration_config.hpp>
#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/atomic_folder.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/viz/map_image.hpp>

#include "app_common.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

namespace {

const char* const kWhatThisIs =
    "Full-knowledge reference tour: with the whole map known, a short route from the start that brings "
    ">= coverage_target of the explorable cells within the lidar's range and line of sight (greedy viewpoint "
    "cover, then the open tour through the viewpoints). An UPPER bound on the optimal watchman route (a "
    "heuristic route that knew the map), not a lower bound: an exploring robot may beat it.";

const char* const kDescription =
    "Computes the full-knowledge reference tour of a map: knowing the whole ground truth, the route\n"
    "from the start that brings every explorable cell (the area a trial's exploration_rate counts)\n"
    "within the lidar's range and line of sight, up to --coverage (default 99 %). Viewpoint candidates\n"
    "lie on a lattice over the cells the robot centre can reach; a greedy set cover picks viewpoints\n"
    "(the start's own view counts first), and an open tour over path distances orders them (exact for\n"
    "up to 12 viewpoints, 2-opt/Or-opt beyond). Its distance is an UPPER bound on the optimal watchman\n"
    "route (a heuristic route that knew the map), NOT a lower bound: a trial can be shorter than it.\n"
    "time_s is the distance at the robot's top speed (no turns, no acceleration).\n\n"
    "The start is --start, else drawn from --seed exactly as fhdrl_explore and fhdrl_bench draw it, so\n"
    "the reference starts where the trials start. Lidar range, beams and top speed come from the config.\n\n"
    "Example:\n  fhdrl_reference --map data/maps/scenario2.yaml --seed 1 --out out/ref_s2\n"
    "writes out/ref_s2/reference.json (distance_m, time_s, the viewpoints in order) and reference.png\n"
    "(the viewpoints numbered, the legs as straight lines, the start marked) and prints the JSON.";

struct Options {
  std::string map_path, start_text, config_path, out_dir;
  std::uint64_t seed = 1;
  std::optional<double> spacing, coverage;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--map", o.map_path, "ROS map_server YAML of the ground-truth world")->required();
  app.add_option("--start", o.start_text, "start pose X,Y,YAW (metres, radians, map frame) [default: drawn from the seed]");
  fhdrl::app::add_seed_option(app, "--seed", o.seed, "seed of the start pose draw (as the trials draw it)");
  app.add_option("--config", o.config_path, "YAML overriding defaults (see configs/default.yaml): inflation, lidar, robot");
  app.add_option("--spacing", o.spacing, "viewpoint lattice spacing, metres [default 0.35]");
  app.add_option("--coverage", o.coverage, "fraction of the explorable cells to see, (0, 1] [default 0.99]");
  app.add_option("--out", o.out_dir, "directory for reference.json and reference.png")->required();
}

// To `decimals` places (dividing by the power of ten gives the double nearest the decimal).
double rounded(double v, int decimals) {
  const double p = std::pow(10.0, decimals);
  return std::round(v * p) / p;
}

nlohmann::ordered_json reference_json(const Options& o, const fhdrl::Pose2& start, bool drawn, const fhdrl::ReferenceTour& tour,
                              const fhdrl::ReferenceTourConfig& reference, double wall_s) {
  nlohmann::ordered_json viewpoints = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < tour.viewpoints.size(); ++k)
    viewpoints.push_back({{"order", k}, {"x", rounded(tour.viewpoints[k].x(), 3)},
                          {"y", rounded(tour.viewpoints[k].y(), 3)}, {"start", k == 0}});
  nlohmann::ordered_json j;
  j["what"] = kWhatThisIs;
  j["map"] = o.map_path;
  j["start"] = {{"x", start.x}, {"y", start.y}, {"yaw", start.yaw}};
  j["start_from"] = drawn ? "seed" : "--start";
  j["seed"] = drawn ? nlohmann::ordered_json(o.seed) : nlohmann::ordered_json(nullptr);
  j["distance_m"] = rounded(tour.distance_m, 3);
  j["distance_note"] = "upper bound on the optimal watchman route (metres of path), not a lower bound";
  j["time_s"] = rounded(tour.time_s, 2);
  j["time_note"] = "distance_m at top_speed_mps: no turns, no acceleration";
  j["covered_fraction"] = tour.covered_fraction;
  j["reached_target"] = tour.reached_target;
  j["explorable_cells"] = tour.explorable_cells;
  j["covered_cells"] = tour.covered_cells;
  j["candidates"] = tour.candidates;
  j["exact_order"] = tour.exact_order;
  j["viewpoints"] = viewpoints;
  j["settings"] = {{"viewpoint_spacing_m", reference.viewpoint_spacing_m},
                   {"coverage_target", reference.coverage_target},
                   {"lidar_range_m", reference.lidar_range_m},
                   {"lidar_rays", reference.lidar_rays},
                   {"top_speed_mps", reference.top_speed_mps}};
  j["wall_s"] = rounded(wall_s, 3);
  return j;
}

// The map with the legs as straight lines, the viewpoints numbered in tour order, the start marked.
cv::Mat reference_figure(const fhdrl::OccupancyGrid& grid, const fhdrl::Pose2& start, const fhdrl::ReferenceTour& tour) {
  const fhdrl::GridGeometry& g = grid.geometry;
  const int scale = fhdrl::readable_scale(g);
  cv::Mat img = fhdrl::render_grid(grid, scale);
  const cv::Scalar orange(0, 140, 255), blue(255, 80, 0), magenta(200, 0, 200);
  const int mark = std::max(3, scale + 1), thick = std::max(1, scale / 2);
  const double font = 0.4 + 0.05 * scale;
  for (std::size_t k = 1; k < tour.viewpoints.size(); ++k)
    cv::line(img, fhdrl::to_pixel(g, tour.viewpoints[k - 1], scale), fhdrl::to_pixel(g, tour.viewpoints[k], scale), orange,
             thick, cv::LINE_AA);
  for (std::size_t k = 1; k < tour.viewpoints.size(); ++k) {
    const cv::Point p = fhdrl::to_pixel(g, tour.viewpoints[k], scale);
    cv::circle(img, p, mark, blue, cv::FILLED, cv::LINE_AA);
    cv::putText(img, std::to_string(k), {p.x + mark + 1, p.y - mark - 1}, cv::FONT_HERSHEY_SIMPLEX, font, blue, 1,
                cv::LINE_AA);
  }
  const cv::Point s = fhdrl::to_pixel(g, start.position(), scale);
  const int r = std::max(4, static_cast<int>(0.15 / g.resolution * scale));
  cv::circle(img, s, r, magenta, cv::FILLED, cv::LINE_AA);
  // Image y grows downwards, the map's y upwards.
  cv::line(img, s,
           {s.x + static_cast<int>(std::lround(2.0 * r * std::cos(start.yaw))),
            s.y - static_cast<int>(std::lround(2.0 * r * std::sin(start.yaw)))},
           magenta, thick, cv::LINE_AA);
  cv::putText(img, "start", {s.x + r + 2, s.y + r + 12}, cv::FONT_HERSHEY_SIMPLEX, font, magenta, 1, cv::LINE_AA);
  return img;
}

int reference(const Options& o) {
  fhdrl::ExplorationConfig config;
  if (!o.config_path.empty()) config = fhdrl::load_exploration_config(o.config_path);
  config.validate();
  fhdrl::ReferenceTourConfig reference = fhdrl::reference_tour_config(config);
  if (o.spacing) reference.viewpoint_spacing_m = *o.spacing;
  if (o.coverage) reference.coverage_target = *o.coverage;
  try {
    reference.validate();
  } catch (const fhdrl::ParameterError& e) {  // name the flag, not the struct field
    const std::string flag = e.field() == "viewpoint_spacing_m" ? "--spacing"
                             : e.field() == "coverage_target"   ? "--coverage"
                                                                : e.field();
    throw fhdrl::ParameterError(flag, std::string(e.what()).substr(e.field().size() + 2));
  }
  const fhdrl::LoadedMap map = fhdrl::load_map(o.map_path);
  const bool drawn = o.start_text.empty();
  const fhdrl::Pose2 start =
      drawn ? fhdrl::default_start_pose(map.grid, config, o.seed) : fhdrl::parse_pose(o.start_text, "--start");

  const auto wall_start = std::chrono::steady_clock::now();
  const fhdrl::ReferenceTour tour = [&] {
    try {
      return fhdrl::reference_tour(map.grid, config, start, reference);
    } catch (const fhdrl::ParameterError& e) {  // a bad start is the flag's fault when it was given
      if (drawn || e.field() != "start") throw;
      throw fhdrl::ParameterError("--start", std::string(e.what()).substr(e.field().size() + 2));
    }
  }();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  fhdrl::AtomicFolder out(o.out_dir);  // both files appear together, or neither
  const std::string json = reference_json(o, start, drawn, tour, reference, wall_s).dump(2) + "\n";
  fhdrl::write_file_atomically(out.file("reference.json"), json);
  fhdrl::write_png(reference_figure(map.grid, start, tour), out.file("reference.png"));
  out.commit();
  std::cout << json;
  std::cerr << "reference tour " << tour.distance_m << " m through " << tour.viewpoints.size()
            << " viewpoints (start included); outputs in " << o.out_dir << "/ (reference.json, reference.png)\n";
  return fhdrl::app::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{kDescription, "fhdrl_reference"};
  Options options;
  add_options(cli, options);
  return fhdrl::app::run(cli, argc, argv, [&] { return reference(options); });
}
