// Exploration config, trials and their reports.
#include "bindings.hpp"

#include <fhdrl/exploration/controller_factory.hpp>
#include <fhdrl/exploration/exploration_config.hpp>
#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/exploration/trial_report.hpp>

#include <nanobind/ndarray.h>
#include <nanobind/stl/function.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

namespace fhdrl::python {

namespace {

// An (n, 2) float64 array of map-frame points, metres (a copy).
nb::ndarray<nb::numpy, double, nb::ndim<2>> points_array(const std::vector<Vec2>& points) {
  std::vector<double> xy;
  xy.reserve(2 * points.size());
  for (const Vec2& p : points) {
    xy.push_back(p.x());
    xy.push_back(p.y());
  }
  return owned_array<double, nb::ndim<2>>(std::move(xy), {points.size(), 2});
}

ExplorationConfig load_config(const std::optional<std::string>& path, const std::optional<std::string>& overrides_yaml) {
  ExplorationConfig config;
  if (path) config = load_exploration_config(*path);
  if (overrides_yaml)
    config = load_yaml_text(*overrides_yaml, "overrides",
                            [&](const std::string& p) { return load_exploration_config(p, config); });
  config.validate();
  return config;
}

std::optional<std::string> field_value(const ExplorationConfig& config, const std::string& key) {
  for (const auto& [k, v] : exploration_config_fields(config))
    if (k == key) return v;
  return std::nullopt;
}

void bind_config(nb::module_& m) {
  nb::class_<ExplorationConfig>(m, "ExplorationConfig",
                                "Everything one trial is configured by (configs/default.yaml's keys).")
      .def(nb::init<>())
      .def_static("load", &load_config, nb::arg("path") = nb::none(), nb::arg("overrides_yaml") = nb::none(),
                  "The defaults, then the YAML file at `path`, then the YAML text `overrides_yaml` (errors name "
                  "\"overrides\"), validated.")
      .def("fields", &exploration_config_fields, "Every field as (\"section.key\", value as YAML text).")
      .def("get", &field_value, nb::arg("key"), "One field's value as YAML text, None for an unknown key.")
      .def_rw("selector", &ExplorationConfig::selector)
      .def_prop_rw("time_limit_s", [](const ExplorationConfig& c) { return c.loop.time_limit_s; },
                   [](ExplorationConfig& c, double v) { c.loop.time_limit_s = v; })
      .def("validate", &ExplorationConfig::validate);
}

void bind_result(nb::module_& m) {
  nb::class_<TrialResult>(m, "TrialResult", "What one trial measured (ground truth; metres, seconds, percent).")
      .def_ro("completed", &TrialResult::completed)
      .def_prop_ro("end_reason", [](const TrialResult& r) { return std::string(to_string(r.end_reason)); })
      .def_ro("time_s", &TrialResult::time_s)
      .def_ro("distance_m", &TrialResult::distance_m)
      .def_ro("exploration_rate", &TrialResult::exploration_rate)
      .def_ro("collisions", &TrialResult::collisions)
      .def_ro("goals", &TrialResult::goals)
      .def_ro("blacklisted", &TrialResult::blacklisted)
      .def_ro("recoveries", &TrialResult::recoveries)
      .def_ro("replans", &TrialResult::replans)
      .def_ro("selections", &TrialResult::selections)
      .def_ro("explorable_area_m2", &TrialResult::explorable_area_m2)
      .def_prop_ro("trajectory", [](const TrialResult& r) { return points_array(r.trajectory); }, nb::rv_policy::move,
                   "(n, 2) map-frame positions, metres.")
      .def_prop_ro("goal_points", [](const TrialResult& r) { return points_array(r.goal_points); }, nb::rv_policy::move)
      .def_prop_ro("timeline", [](const TrialResult& r) {
        std::vector<std::tuple<double, double, double>> rows;
        for (const auto& s : r.timeline) rows.emplace_back(s.t_s, s.distance_m, s.exploration_rate);
        return rows;
      }, "[(t_s, distance_m, exploration_rate)] at 1 Hz.")
      .def_ro("end_explanation", &TrialResult::end_explanation,
              "Why it ended, and the ground-truth check of `completed`, in one sentence.")
      .def_prop_ro("remaining_frontiers", [](const TrialResult& r) {
        std::vector<std::tuple<double, double, double, int, std::string>> rows;
        for (const RemainingFrontier& f : r.remaining_frontiers)
          rows.emplace_back(f.centroid.x(), f.centroid.y(), f.length_m, f.cells, to_string(f.fate));
        return rows;
      }, "[(x, y, length_m, cells, fate)]: every frontier on the final map and why it was left (fate as in "
         "summary.json's why_it_ended).")
      .def_prop_ro("missed_patches", [](const TrialResult& r) {
        std::vector<std::tuple<double, double, int, int, double>> rows;
        for (const MissedPatch& p : r.missed_patches)
          rows.emplace_back(p.centroid.x(), p.centroid.y(), p.cells, p.marked_occupied, p.area_m2);
        return rows;
      }, "[(x, y, cells, marked_occupied, area_m2)]: the explorable area not known free when exploration ended "
         "(unknown, or marked occupied where the world is free), by 8-connected patch, largest first.")
      .def_prop_ro("return_home", [](const TrialResult& r) {
        return std::make_tuple(r.return_home.attempted, r.return_home.reached, r.return_home.time_s,
                               r.return_home.distance_m);
      }, "(attempted, reached, time_s, distance_m) of the drive back to the start (loop.return_to_start).")
      .def_prop_ro("dynamic_collisions", [](const TrialResult& r) {
        int n = 0;
        for (const CollisionEvent& e : r.collision_events) n += e.dynamic;
        return n;
      }, "Collisions with moving obstacles (of `collisions`).")
      .def_ro("moving_marks_taken_back", &TrialResult::moving_marks_taken_back,
              "Map cells set back after a moving obstacle left them (moved_obstacles section).")
      .def_ro("moving_obstacle_wait_s", &TrialResult::moving_obstacle_wait_s,
              "Seconds the loop waited to end for marks of moving obstacles to clear.")
      .def_ro("shield_interventions", &TrialResult::shield_interventions,
              "Control periods in which the loop's dynamic_shield replaced the command.")
      .def_ro("stopping_guard_interventions", &TrialResult::stopping_guard_interventions,
              "Control periods in which the loop braked because the command's stop would touch a lethal cell "
              "(loop.stopping_guard).")
      .def_ro("make_room_moves", &TrialResult::make_room_moves,
              "Control periods in which the robot drove straight away from a tracked blob within "
              "loop.make_room_gap_m of it (loop.make_room).");
}

std::string trial_summary(const ExplorationTrial& trial, const std::string& map, std::uint64_t seed, const Pose2& start,
                          const std::string& controller) {
  TrialInfo info;
  info.map = map;
  info.selector = trial.config().selector;
  info.controller = controller;
  info.seed = seed;
  info.start = start;
  return deterministic_summary_json(trial.result(), info);
}

void bind_trial(nb::module_& m) {
  nb::class_<ExplorationTrial>(m, "ExplorationTrial",
                               "One exploration trial in simulated time: tick() it, or run() it to the end.")
      .def("__init__",
           [](ExplorationTrial* t, const OccupancyGrid& truth, const ExplorationConfig& config,
              const std::optional<Pose2>& start, std::uint64_t seed, const std::string& controller,
              const std::string& weights) {
             const Pose2 pose = start ? *start : default_start_pose(truth, config, seed);
             new (t) ExplorationTrial(truth, config, pose, seed, make_controller(controller, config, weights));
           },
           nb::arg("ground_truth"), nb::arg("config"), nb::arg("start") = nb::none(), nb::arg("seed") = 1,
           nb::arg("controller") = "classical", nb::arg("weights") = "",
           "start None: the seed's default start pose. controller \"classical\" or \"td3\" (weights: the shipped "
           "actor when empty).")
      .def("tick", &ExplorationTrial::tick, nb::call_guard<nb::gil_scoped_release>(),
           "Advances one control period; False once finished.")
      .def("run", [](ExplorationTrial& t) { nb::gil_scoped_release release; return t.run(); },
           nb::rv_policy::reference_internal, "Runs to the end (the GIL is released) and returns the result.")
      .def("run_for", [](ExplorationTrial& t, double seconds) {
        nb::gil_scoped_release release;
        const double until = t.time() + seconds;
        while (t.time() + 1e-9 < until && t.tick()) {}
        return !t.finished();
      }, nb::arg("seconds"), "Ticks for `seconds` of simulated time; False once finished.")
      .def_prop_ro("finished", &ExplorationTrial::finished)
      .def_prop_ro("result", &ExplorationTrial::result, nb::rv_policy::reference_internal)
      .def_prop_ro("time", &ExplorationTrial::time, "Simulated seconds.")
      .def_prop_ro("pose", &ExplorationTrial::pose, "Ground truth, map frame.")
      .def_prop_ro("distance", &ExplorationTrial::distance, "Ground-truth metres travelled so far.")
      .def_prop_ro("exploration_rate", &ExplorationTrial::exploration_rate, "Percent of the explorable area known.")
      .def_prop_ro("ground_truth", &ExplorationTrial::ground_truth, nb::rv_policy::reference_internal)
      .def_prop_ro("explored", &ExplorationTrial::explored, nb::rv_policy::reference_internal,
                   "The robot's own map (its .data is a view: read it, do not write it).")
      .def_prop_ro("costmap", &ExplorationTrial::costmap, nb::rv_policy::reference_internal)
      .def_prop_ro("frontiers", &ExplorationTrial::frontiers, "Frontiers of the last detection (copies).")
      .def_prop_ro("goal", [](const ExplorationTrial& t) -> std::optional<std::tuple<double, double>> {
        if (auto g = t.goal()) return std::make_tuple(g->x(), g->y());
        return std::nullopt;
      })
      .def_prop_ro("plan", [](const ExplorationTrial& t) { return points_array(t.plan()); }, nb::rv_policy::move)
      .def_prop_ro("dynamic_obstacles", &ExplorationTrial::dynamic_obstacles)
      .def_prop_ro("config", &ExplorationTrial::config, nb::rv_policy::reference_internal)
      .def("summary_json", &trial_summary, nb::arg("map"), nb::arg("seed"), nb::arg("start"),
           nb::arg("controller") = "classical", "summary.json without wall-clock fields.");
  m.def("default_start_pose", &default_start_pose, nb::arg("ground_truth"), nb::arg("config"), nb::arg("seed"),
        "The seed's start pose: free, with footprint clearance, in the largest reachable region.");
  m.def("controller_names", &controller_names);
}

}  // namespace

void bind_exploration(nb::module_& m) {
  bind_config(m);
  bind_result(m);
  bind_trial(m);
}

}  // namespace fhdrl::python
