#pragma once
// The pieces of the fhdrl._core extension: one function per C++ module binds its types.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <fhdrl/core/error.hpp>
#include <fhdrl/core/types.hpp>

#include <cstddef>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace fhdrl::python {

namespace nb = nanobind;

void bind_errors(nb::module_& m);
void bind_core(nb::module_& m);
void bind_frontier(nb::module_& m);
void bind_sim(nb::module_& m);
void bind_exploration(nb::module_& m);
void bind_learning(nb::module_& m);
void bind_vector_env(nb::module_& m);
void bind_explore_env(nb::module_& m);
void bind_benchmark(nb::module_& m);

/// A numpy array that owns `values` (moved into it): for results the C++ side does not keep.
template <typename T, typename... Extra>
nb::ndarray<nb::numpy, T, Extra...> owned_array(std::vector<T> values, std::initializer_list<std::size_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T, Extra...>(owned->data(), shape, owner);
}

/// Writes `yaml_text` to a private temporary file, calls `load(path)` and removes the file; a
/// FileError about the temporary file is rethrown naming `label` instead (e.g. "overrides").
template <typename Load>
auto load_yaml_text(const std::string& yaml_text, const std::string& label, Load&& load) -> decltype(load(label));

/// The temporary-file half of load_yaml_text: returns the path written.
std::string write_temporary_yaml(const std::string& yaml_text);
/// Removes the file and rethrows the active exception with `path` replaced by `label` in its message.
[[noreturn]] void rethrow_naming(const std::string& path, const std::string& label);

template <typename Load>
auto load_yaml_text(const std::string& yaml_text, const std::string& label, Load&& load) -> decltype(load(label)) {
  const std::string path = write_temporary_yaml(yaml_text);
  try {
    auto result = load(path);
    std::remove(path.c_str());
    return result;
  } catch (...) {
    rethrow_naming(path, label);
  }
}

}  // namespace fhdrl::python
