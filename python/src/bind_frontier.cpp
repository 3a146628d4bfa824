// Frontier detection and every selector.
#include "bindings.hpp"

#include <fhdrl/exploration/exploration_config.hpp>
#include <fhdrl/frontier/frontier_detector.hpp>
#include <fhdrl/frontier/incremental_frontiers.hpp>
#include <fhdrl/planning/inflation.hpp>
#include <fhdrl/scoring/frontier_selector.hpp>

#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

#include <memory>
#include <optional>

namespace fhdrl::python {

namespace {

std::optional<std::tuple<double, double>> optional_point(const std::optional<Vec2>& p) {
  if (!p) return std::nullopt;
  return std::make_tuple(p->x(), p->y());
}

// The cells of a frontier as an (n, 2) int32 array of (x, y), a copy.
nb::ndarray<nb::numpy, std::int32_t, nb::ndim<2>> cells_array(const Frontier& f) {
  std::vector<std::int32_t> xy;
  xy.reserve(2 * f.cells.size());
  for (const Cell& c : f.cells) {
    xy.push_back(c.x);
    xy.push_back(c.y);
  }
  return owned_array<std::int32_t, nb::ndim<2>>(std::move(xy), {f.cells.size(), 2});
}

/// One detection and selection from a pose: what fhdrl_frontiers prints.
struct SelectResult {
  std::vector<Frontier> frontiers;
  Selection selection;
  Costmap costmap;
  PathDistanceField path_distances;
};

// A selector that keeps its caches between calls (gain, tour): one per exploration run.
class SelectorHandle {
 public:
  SelectorHandle(const std::string& name, const ExplorationConfig& config)
      : selector_(make_selector(name, config.heuristic)), detector_(config.frontier), inflation_(config.inflation) {}

  std::string name() const { return selector_->name(); }

  std::unique_ptr<SelectResult> select(const OccupancyGrid& grid, const Pose2& pose, const Costmap* costmap) {
    auto out = std::make_unique<SelectResult>();
    out->costmap = costmap ? *costmap : inflate(grid, inflation_);
    if (!(out->costmap.geometry == grid.geometry)) throw ParameterError("costmap", "must have the grid's geometry");
    out->frontiers = detector_.detect(grid, out->costmap, pose);
    out->path_distances = detector_.path_distances();
    out->selection = selector_->select(out->frontiers, SelectionContext{out->costmap, pose, &out->path_distances});
    return out;
  }

 private:
  std::unique_ptr<FrontierSelector> selector_;
  FrontierDetector detector_;
  InflationConfig inflation_;
};

void bind_frontier_types(nb::module_& m) {
  nb::class_<Frontier>(m, "Frontier", "An 8-connected cluster of frontier cells; points in the map frame, metres.")
      .def_prop_ro("cells", &cells_array, nb::rv_policy::move, "(n, 2) int32 array of (x, y) cells (a copy).")
      .def_prop_ro("centroid", [](const Frontier& f) { return std::make_tuple(f.centroid.x(), f.centroid.y()); })
      .def_ro("radius_m", &Frontier::radius_m)
      .def_ro("length_m", &Frontier::length_m)
      .def_prop_ro("size", [](const Frontier& f) { return f.cells.size(); }, "Number of cells.")
      .def_prop_ro("goal", [](const Frontier& f) { return optional_point(f.goal); }, "Reachable goal point or None.")
      .def_ro("path_distance_m", &Frontier::path_distance_m)
      .def_prop_ro("reachable", &Frontier::reachable);
  nb::class_<FrontierScore>(m, "FrontierScore", "A selector's scores of one frontier; h is minimised.")
      .def_ro("D", &FrontierScore::D)
      .def_ro("O", &FrontierScore::O)
      .def_ro("h", &FrontierScore::h)
      .def_ro("reachable", &FrontierScore::reachable)
      .def_ro("gain_m2", &FrontierScore::gain_m2)
      .def_ro("tour_rank", &FrontierScore::tour_rank);
  nb::class_<Selection>(m, "Selection")
      .def_ro("scores", &Selection::scores)
      .def_ro("chosen", &Selection::chosen, "Index of the chosen frontier, None when none is reachable.");
  nb::class_<SelectResult>(m, "SelectResult", "Frontiers seen from one pose, their scores and the choice.")
      .def_ro("frontiers", &SelectResult::frontiers)
      .def_prop_ro("scores", [](const SelectResult& r) { return r.selection.scores; })
      .def_prop_ro("chosen", [](const SelectResult& r) { return r.selection.chosen; })
      .def_ro("costmap", &SelectResult::costmap, nb::rv_policy::reference_internal);
}

}  // namespace

void bind_frontier(nb::module_& m) {
  bind_frontier_types(m);
  nb::class_<SelectorHandle>(m, "Selector",
                             "A frontier selector by name with the detector and inflation of a config; keeps the "
                             "selector's caches between calls (use one per exploration run).")
      .def(nb::init<const std::string&, const ExplorationConfig&>(), nb::arg("name"), nb::arg("config"))
      .def_prop_ro("name", &SelectorHandle::name)
      .def("select", &SelectorHandle::select, nb::arg("grid"), nb::arg("pose"), nb::arg("costmap") = nb::none(),
           "Detects frontiers on `grid` seen from `pose` (map frame), scores them and chooses one. The costmap is "
           "the grid inflated by the config unless given.");
  m.def("selector_names", &selector_names, "The names make_selector accepts.");
  nb::class_<IncrementalFrontierDetector>(
      m, "IncrementalFrontierDetector",
      "Frontier clusters kept up to date from the rectangle of cells a map update changed, equal after "
      "every update to a full detection of the same map with the config's frontier settings (same "
      "clusters, cells in the same order). Frontiers carry no goal points: Selector.select finds those.")
      .def("__init__",
           [](IncrementalFrontierDetector* d, const ExplorationConfig& config) {
             new (d) IncrementalFrontierDetector(config.frontier);
           },
           nb::arg("config"))
      .def("reset", &IncrementalFrontierDetector::reset, nb::arg("grid"), "Detects every frontier of `grid` afresh.")
      .def(
          "update",
          [](IncrementalFrontierDetector& d, const OccupancyGrid& grid, std::tuple<int, int, int, int> changed) {
            const auto [x0, y0, x1, y1] = changed;
            d.update(grid, CellRect{x0, y0, x1, y1});
          },
          nb::arg("grid"), nb::arg("changed"),
          "Updates after the cells in `changed` = (x0, y0, x1, y1), cells, half-open, changed value; every "
          "other cell must be as at the last call. The first call detects everything.")
      .def("frontiers", &IncrementalFrontierDetector::frontiers, "The frontiers, in a full detection's order.")
      .def("__len__", &IncrementalFrontierDetector::size);
}

}  // namespace fhdrl::python
