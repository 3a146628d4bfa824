// The core of fhdrl/Explore-v0: a trial whose frontier selections are decisions taken from Python.
#include "bindings.hpp"
#include "explore_session.hpp"

#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>

namespace fhdrl::python {

void bind_explore_env(nb::module_& m) {
  m.attr("EXPLORE_FEATURES") = kExploreFeatures;
  nb::class_<ExploreSession>(m, "ExploreSession",
                             "An exploration trial paused at every frontier selection: features() describe the K "
                             "nearest reachable candidates (valid, path_distance_m, gain_m2, D, O, length_m), "
                             "choose(k) takes one and runs to the next selection or the end.")
      .def("__init__",
           [](ExploreSession* s, const OccupancyGrid& truth, const ExplorationConfig& config, std::uint64_t seed,
              const std::string& controller, const std::string& weights, int candidates) {
             nb::gil_scoped_release release;
             new (s) ExploreSession(truth, config, seed, controller, weights, candidates);
           },
           nb::arg("ground_truth"), nb::arg("config"), nb::arg("seed"), nb::arg("controller") = "classical",
           nb::arg("weights") = "", nb::arg("candidates") = 8)
      .def("choose", &ExploreSession::choose, nb::arg("k"), nb::call_guard<nb::gil_scoped_release>())
      .def_prop_ro("finished", &ExploreSession::finished)
      .def_prop_ro("candidates", &ExploreSession::candidates)
      .def("features", [](const ExploreSession& s) {
        return owned_array<float, nb::ndim<2>>(
            s.features(), {static_cast<std::size_t>(s.candidates()), static_cast<std::size_t>(kExploreFeatures)});
      }, "(K, 6) float32 features of the pending decision (zeros once finished).")
      .def_prop_ro("trial", &ExploreSession::trial, nb::rv_policy::reference_internal)
      .def_prop_ro("explored_m2", &ExploreSession::explored_m2, "Square metres of the explorable area known now.");
}

}  // namespace fhdrl::python
