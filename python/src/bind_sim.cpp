// The simulator: a Box2D world from a ground-truth map, the waffle_pi and its lidar.
#include "bindings.hpp"

#include <fhdrl/exploration/exploration_config.hpp>
#include <fhdrl/sim/simulation.hpp>

#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/vector.h>

namespace fhdrl::python {

namespace {

nb::ndarray<nb::numpy, float, nb::ndim<1>> ranges_copy(const LaserScan& scan) {
  return owned_array<float, nb::ndim<1>>(scan.ranges, {scan.ranges.size()});
}

}  // namespace

void bind_sim(nb::module_& m) {
  nb::class_<Simulation>(m, "Simulation",
                         "A deterministic world on a fixed step (config's sim, robot, lidar, obstacles, odometry "
                         "sections): the same map, config, start and seed give bit-identical runs.")
      .def("__init__",
           [](Simulation* s, const OccupancyGrid& truth, const ExplorationConfig& config, const Pose2& start,
              std::uint64_t seed) { new (s) Simulation(truth, config.sim, start, seed); },
           nb::arg("ground_truth"), nb::arg("config"), nb::arg("start"), nb::arg("seed") = 1,
           "ParameterError when the start pose's footprint touches a solid cell.")
      .def("step", [](Simulation& s, double v, double omega) { s.step(Twist{v, omega}); }, nb::arg("v"),
           nb::arg("omega"), "One physics step (1/physics_hz s) under a command, robot frame (m/s, rad/s), clamped to the limits.")
      .def("step_for",
           [](Simulation& s, double v, double omega, double seconds) {
             const int steps = static_cast<int>(std::lround(seconds * s.config().physics_hz));
             for (int k = 0; k < steps; ++k) s.step(Twist{v, omega});
           },
           nb::arg("v"), nb::arg("omega"), nb::arg("seconds"), nb::call_guard<nb::gil_scoped_release>(),
           "The same command for `seconds` of simulated time.")
      .def_prop_ro("scan_ready", &Simulation::scan_ready, "A new periodic scan came with the last step.")
      .def_prop_ro("scan", [](const Simulation& s) { return ranges_copy(s.last_scan()); }, nb::rv_policy::move,
                   "The latest periodic scan's ranges, float32 metres (+inf: no return, NaN: a dropout), beam 0 along robot x.")
      .def_prop_ro("last_scan", &Simulation::last_scan, nb::rv_policy::copy)
      .def_prop_ro("time", &Simulation::time, "Simulated seconds.")
      .def_prop_ro("pose", &Simulation::pose, "Ground truth, map frame.")
      .def_prop_ro("odometry", &Simulation::odometry, "Odometry pose, odom frame (drifts when enabled).")
      .def_prop_ro("velocity", [](const Simulation& s) { return s.velocity(); })
      .def_prop_ro("distance_travelled", &Simulation::distance_travelled, "Ground-truth path length, metres.")
      .def_prop_ro("collisions", &Simulation::collisions)
      .def_prop_ro("static_collisions", &Simulation::static_collisions)
      .def_prop_ro("dynamic_collisions", &Simulation::dynamic_collisions)
      .def_prop_ro("in_contact", &Simulation::in_contact)
      .def_prop_ro("dynamic_obstacles", &Simulation::dynamic_obstacle_poses, "Obstacle poses, map frame.");
}

}  // namespace fhdrl::python
