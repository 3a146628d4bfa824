// The TD3 navigation environment exactly as fhdrl_train trains on it, and actors from weights files.
#include "bindings.hpp"
#include "local_nav.hpp"

#include <fhdrl/learning/td3_training_config.hpp>
#include <fhdrl/nn/mlp_io.hpp>

#include <nanobind/ndarray.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

namespace fhdrl::python {

Td3TrainingConfig load_training_config(const std::optional<std::string>& path,
                                       const std::optional<std::string>& overrides_yaml) {
  Td3TrainingConfig config = path ? load_td3_training_config(*path) : Td3TrainingConfig{};
  if (overrides_yaml)
    config = load_yaml_text(*overrides_yaml, "overrides",
                            [&](const std::string& p) { return load_td3_training_config(p, config); });
  config.validate();
  load_env_maps(config.env, config.map_paths);
  return config;
}

namespace {

using FloatArray = nb::ndarray<nb::numpy, float, nb::ndim<1>>;
using ActionArray = nb::ndarray<const float, nb::ndim<1>, nb::c_contig>;

FloatArray float_copy(const float* data, std::size_t n) {
  return owned_array<float, nb::ndim<1>>(std::vector<float>(data, data + n), {n});
}

// The actor of a weights file: forward passes from numpy.
struct Actor {
  LoadedMlp loaded;

  FloatArray forward(nb::ndarray<const float, nb::ndim<1>, nb::c_contig> input) {
    const auto n = static_cast<std::size_t>(loaded.mlp.input_size());
    if (input.shape(0) != n)
      throw ParameterError("input", "must hold " + std::to_string(n) + " floats, got " + std::to_string(input.shape(0)));
    std::vector<float> out(static_cast<std::size_t>(loaded.mlp.output_size()));
    loaded.mlp.forward(input.data(), out.data());
    return float_copy(out.data(), out.size());
  }
};

void bind_local_nav(nb::module_& m) {
  nb::class_<LocalNav>(m, "LocalNav",
                       "The TD3 training task (NavEnv): one action = 2 floats in [-1, 1] for one 0.2 s lidar period.")
      .def(nb::init<const Td3TrainingConfig&>(), nb::arg("config"))
      .def_prop_ro("obs_dim", &LocalNav::obs_dim)
      .def("reset", [](LocalNav& env, std::uint64_t episode_seed) { return float_copy(env.reset(episode_seed), env.obs_dim()); },
           nb::arg("episode_seed"), "Starts the episode of that seed; returns the first observation (float32).")
      .def("step",
           [](LocalNav& env, ActionArray action) {
             if (action.shape(0) != 2) throw ParameterError("action", "must hold 2 floats");
             const NavStep s = env.step(action.data());
             return std::make_tuple(float_copy(s.obs, env.obs_dim()), s.reward, s.terminal, s.truncated,
                                    outcome_name(s.outcome));
           },
           nb::arg("action"), "(obs, reward, terminated, truncated, outcome) of one action period.")
      .def_prop_ro("ended", &LocalNav::ended)
      .def_prop_ro("goal", [](const LocalNav& env) { return std::make_tuple(env.env().goal().x(), env.env().goal().y()); })
      .def_prop_ro("pose", [](const LocalNav& env) { return env.env().simulation().pose(); })
      .def_prop_ro("elapsed", [](const LocalNav& env) { return env.env().elapsed(); }, "Simulated seconds this episode.")
      .def_prop_ro("world", [](const LocalNav& env) { return env.env().world(); }, nb::rv_policy::move, "The episode's arena (a copy).")
      .def("actor_metadata", [](const LocalNav& env) { return env.actor_metadata(); },
           "The observation layout an actor trained here must carry in its safetensors metadata.");
}

void bind_actor(nb::module_& m) {
  nb::class_<Actor>(m, "Actor", "An MLP from a safetensors file (our own inference, no libtorch).")
      .def("__init__", [](Actor* a, const std::string& path) { new (a) Actor{load_mlp_with_metadata(path)}; },
           nb::arg("path"), "FileError / FormatError name the file and what is wrong with it.")
      .def_prop_ro("layer_sizes", [](const Actor& a) { return a.loaded.mlp.layer_sizes(); })
      .def_prop_ro("metadata", [](const Actor& a) { return a.loaded.metadata; })
      .def("forward", &Actor::forward, nb::arg("input"), "One forward pass (float32 in, float32 out).")
      .def("__call__", &Actor::forward, nb::arg("input"));
  m.def("load_weights", [](const std::string& path) { return Actor{load_mlp_with_metadata(path)}; }, nb::arg("path"),
        "The actor of a weights file.");
}

}  // namespace

void bind_learning(nb::module_& m) {
  nb::class_<Td3TrainingConfig>(m, "TrainingConfig", "fhdrl_train's config (configs/td3.yaml's keys).")
      .def_static("load", &load_training_config, nb::arg("path") = nb::none(), nb::arg("overrides_yaml") = nb::none(),
                  "The compiled defaults, then the file, then the YAML text `overrides_yaml`, validated; maps loaded.")
      .def("fields", &td3_training_config_fields, "Every field as (\"section.key\", value as YAML text).")
      .def_prop_ro("seed", [](const Td3TrainingConfig& c) { return c.seed; });
  m.def("training_episode_seed", &training_episode_seed, nb::arg("seed"), nb::arg("episode"),
        "The seed fhdrl_train gives training episode `episode` of a run seeded `seed`.");
  bind_local_nav(m);
  bind_actor(m);
}

}  // namespace fhdrl::python
