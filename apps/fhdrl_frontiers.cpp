// fhdrl_frontiers: detect, score and rank the frontiers of a map seen from one robot pose.
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/pose_text.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/planning/inflation.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>
#include <fhdrl/viz/frontier_figure.hpp>
#include <fhdrl/viz/map_image.hpp>

#include "app_common.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

namespace {

using namespace fhdrl;

const char* kDescription = R"(Detect, score and rank the frontiers of a map from one robot pose.

A frontier is a cluster of free cells next to unknown ones (the FH-DRL paper's Algorithm 1,
8-connected, at least 0.75 m long). The robot's known map here is the loaded map; its costmap is
that map inflated as Nav2 does. Each frontier gets, with the default selector "fh":
  D  distance score in [0,1]: tanh(e^(d/beta) * sigmoid(e^(d/beta) * (1 - csch(d/alpha)))),
     d = straight-line distance robot -> frontier centroid (m); near 0 close by, 1 far away.
  O  occupancy score: the average costmap weight inside the circle through the frontier's farthest
     cell (unknown 0, lethal 1) times sech(frontier length in m); low = mostly unknown, big.
  h  = gamma*D + (1-gamma)*O. The goal is the reachable frontier with the lowest h (marked *).
Other selectors: fh-as-coded (the authors' code), nf (nearest by path), cfe, gdae (D, O empty),
explore-lite (ROS explore_lite's cost), fh-path (h with path distance), gain and tour (with each
viewpoint's gain in m² and, for tour, its place in the tour order; --png draws the tour).

Example:
  fhdrl_frontiers --map data/maps/scenario1.yaml --pose 6.0,5.0,0 --png out/frontiers.png)";

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
  return format_fixed(v, digits);
}

nlohmann::json optional_number(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

struct Options {
  std::string map_path, pose_text, png_path, selector_name = "fh";
  HeuristicConfig heuristic;
  bool json = false;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--map", o.map_path, "map_server YAML file")->required();
  app.add_option("--pose", o.pose_text, "robot pose X,Y,YAW in the map frame (metres, radians)")->required();
  app.add_option("--selector", o.selector_name, "fh | fh-as-coded | nf | cfe | gdae | explore-lite | fh-path | gain | tour")->capture_default_str();
  app.add_option("--alpha", o.heuristic.alpha, "D: where the slope begins (m)")->capture_default_str();
  app.add_option("--beta", o.heuristic.beta, "D: steepness (m)")->capture_default_str();
  app.add_option("--gamma", o.heuristic.gamma, "weight of D in h, in [0,1]")->capture_default_str();
  app.add_flag("--json", o.json, "print JSON instead of a table");
  app.add_option("--png", o.png_path, "also write the frontier figure to this PNG");
}

// The robot must stand on a known, traversable cell of the map for the frontiers to mean anything.
void require_free_pose(const Costmap& costmap, const Pose2& robot, const std::string& map_path) {
  const GridGeometry& g = costmap.geometry;
  const std::string where = "(" + fixed(robot.x, 3) + ", " + fixed(robot.y, 3) + ")";
  const Cell rc = g.cell_of(robot.position());
  if (!g.contains(rc)) {
    const Vec2 hi = g.max_corner();
    throw ParameterError("--pose", where + " is outside the map " + map_path + " which spans [" +
                                       fixed(g.origin.x(), 3) + ", " + fixed(hi.x(), 3) + "] x [" +
                                       fixed(g.origin.y(), 3) + ", " + fixed(hi.y(), 3) + "] m");
  }
  const std::uint8_t cost = costmap.at(rc);
  if (Costmap::traversable(cost)) return;
  const std::string what = cost == Costmap::kLethal      ? "an obstacle"
                           : cost == Costmap::kInscribed ? "an inscribed cell (too close to an obstacle)"
                                                         : "unknown space";
  throw ParameterError("--pose", where + " lies in " + what + " of " + map_path + "; pick a free cell");
}

// The frontiers in tour order (selectors that order a tour), else empty.
std::vector<std::size_t> tour_order(const Selection& sel) {
  std::vector<std::pair<int, std::size_t>> ranked;
  for (std::size_t i = 0; i < sel.scores.size(); ++i)
    if (sel.scores[i].tour_rank) ranked.emplace_back(*sel.scores[i].tour_rank, i);
  std::sort(ranked.begin(), ranked.end());
  std::vector<std::size_t> order;
  for (const auto& [rank, i] : ranked) order.push_back(i);
  return order;
}

void print_json(const std::vector<Frontier>& frontiers, const Selection& sel) {
  nlohmann::json out;
  out["frontiers"] = nlohmann::json::array();
  for (std::size_t i = 0; i < frontiers.size(); ++i) {
    const Frontier& f = frontiers[i];
    const FrontierScore& s = sel.scores[i];
    out["frontiers"].push_back({{"id", i},
                                {"cells", f.cells.size()},
                                {"length_m", f.length_m},
                                {"centroid", {f.centroid.x(), f.centroid.y()}},
                                {"radius_m", f.radius_m},
                                {"D", optional_number(s.D)},
                                {"O", optional_number(s.O)},
                                {"h", optional_number(s.h)},
                                {"gain_m2", optional_number(s.gain_m2)},
                                {"tour_rank", s.tour_rank ? nlohmann::json(*s.tour_rank) : nlohmann::json(nullptr)}});
  }
  out["chosen"] = sel.chosen ? nlohmann::json(*sel.chosen) : nlohmann::json(nullptr);
  const std::vector<std::size_t> order = tour_order(sel);
  if (!order.empty()) out["tour"] = order;
  std::cout << out.dump() << "\n";
}

void print_table(const std::vector<Frontier>& frontiers, const Selection& sel, const std::string& title) {
  std::printf("%s\n", title.c_str());
  std::printf("   %4s %6s %9s %20s %9s %9s %9s %10s %s\n", "id", "cells", "length_m", "centroid", "radius_m", "D", "O",
              "h", "reachable");
  for (std::size_t i = 0; i < frontiers.size(); ++i) {
    const Frontier& f = frontiers[i];
    const FrontierScore& s = sel.scores[i];
    const std::string centroid = "(" + fixed(f.centroid.x(), 2) + ", " + fixed(f.centroid.y(), 2) + ")";
    std::printf(" %c %4zu %6zu %9.2f %20s %9.3f %9s %9s %10s %s\n", sel.chosen == i ? '*' : ' ', i, f.cells.size(),
                f.length_m, centroid.c_str(), f.radius_m, s.D ? fixed(*s.D, 4).c_str() : "-",
                s.O ? fixed(*s.O, 4).c_str() : "-", fixed(s.h, 4).c_str(), s.reachable ? "yes" : "no");
  }
  if (!sel.chosen) std::printf("no reachable frontier\n");
}

int run(const Options& o) {
  const Pose2 robot = parse_pose(o.pose_text, "--pose");
  auto selector = make_selector(o.selector_name, o.heuristic);  // validates the heuristic too
  const LoadedMap map = load_map(o.map_path);
  const Costmap costmap = inflate(map.grid, InflationConfig{});
  require_free_pose(costmap, robot, o.map_path);

  FrontierDetector detector;
  const std::vector<Frontier> frontiers = detector.detect(map.grid, costmap, robot);
  const Selection sel = selector->select(frontiers, SelectionContext{costmap, robot, &detector.path_distances()});
  if (o.json) {
    print_json(frontiers, sel);
  } else {
    char title[256];
    std::snprintf(title, sizeof title, "%s: %zu frontiers, selector %s, robot (%.3f, %.3f, %.3f)", o.map_path.c_str(),
                  frontiers.size(), selector->name().c_str(), robot.x, robot.y, robot.yaw);
    print_table(frontiers, sel, title);
  }
  if (!o.png_path.empty()) {
    std::vector<Vec2> tour;
    for (const std::size_t i : tour_order(sel)) tour.push_back(frontiers[i].goal ? *frontiers[i].goal : frontiers[i].centroid);
    const cv::Mat figure = draw_frontier_figure(map.grid, frontiers, robot, sel.chosen, tour);
    app::create_parent_folders(o.png_path, "--png");
    write_png(figure, o.png_path);
  }
  return app::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{kDescription, "fhdrl_frontiers"};
  Options options;
  add_options(cli, options);
  return fhdrl::app::run(cli, argc, argv, [&] { return run(options); });
}
