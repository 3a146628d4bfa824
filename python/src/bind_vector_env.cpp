// The native vector env: n LocalNavs stepped in C++ on worker threads with the GIL released.
#include "bindings.hpp"
#include "local_nav.hpp"

#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

namespace fhdrl::python {

namespace {

nb::ndarray<nb::numpy, float> observations(const LocalNavVector& v) {
  return owned_array<float>(v.obs(), {static_cast<std::size_t>(v.size()), static_cast<std::size_t>(v.obs_dim())});
}

template <typename T>
nb::ndarray<nb::numpy, T> per_env(const std::vector<T>& values) {
  return owned_array<T>(values, {values.size()});
}

}  // namespace

void bind_vector_env(nb::module_& m) {
  nb::class_<LocalNavVector>(m, "LocalNavVector", "n LocalNav envs stepped together on C++ worker threads.")
      .def(nb::init<const Td3TrainingConfig&, int, int>(), nb::arg("config"), nb::arg("num_envs"), nb::arg("threads") = 0)
      .def_prop_ro("num_envs", &LocalNavVector::size)
      .def_prop_ro("obs_dim", &LocalNavVector::obs_dim)
      .def_prop_ro("threads", &LocalNavVector::threads)
      .def("reset",
           [](LocalNavVector& v, const std::vector<std::uint64_t>& seeds) {
             {
               nb::gil_scoped_release release;
               v.reset(seeds);
             }
             return observations(v);
           },
           nb::arg("seeds"), "Restarts sub-env i's episode stream at seeds[i]; returns obs (n, obs_dim).")
      .def("step",
           [](LocalNavVector& v, nb::ndarray<const float, nb::ndim<2>, nb::c_contig> actions) {
             if (actions.shape(0) != static_cast<std::size_t>(v.size()) || actions.shape(1) != 2)
               throw ParameterError("actions", "must have shape (" + std::to_string(v.size()) + ", 2)");
             {
               nb::gil_scoped_release release;
               v.step(actions.data());
             }
             return std::make_tuple(observations(v), per_env(v.rewards()), per_env(v.terminated()),
                                    per_env(v.truncated()), v.outcomes());
           },
           nb::arg("actions"),
           "(obs, rewards, terminated, truncated, outcomes); an env whose episode ended restarts at its next step "
           "(that step returns its reset observation with reward 0).");
}

}  // namespace fhdrl::python
