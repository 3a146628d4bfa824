// fhdrl._core: the C++ library as a Python extension. The Python package (fhdrl/) re-exports it
// with friendlier signatures; see python/README.md.
#include "bindings.hpp"

#include <fhdrl/core/error.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

namespace fhdrl::python {

std::string write_temporary_yaml(const std::string& yaml_text) {
  static std::random_device device;
  const auto dir = std::filesystem::temp_directory_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const auto path = dir / ("fhdrl-config-" + std::to_string(device()) + ".yaml");
    if (std::filesystem::exists(path)) continue;
    std::ofstream out(path);
    out << yaml_text;
    if (!out) throw FileError(path.string(), "cannot write a temporary config file");
    return path.string();
  }
  throw FileError(dir.string(), "cannot create a temporary config file");
}

namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// The message of `e` about `path`, reworded about `label`, without the leading "label: ".
std::string reworded(const std::exception& e, const std::string& path, const std::string& label) {
  std::string text = replaced(e.what(), path, label);
  const std::string prefix = label + ": ";
  return text.compare(0, prefix.size(), prefix) == 0 ? text.substr(prefix.size()) : text;
}

}  // namespace

void rethrow_naming(const std::string& path, const std::string& label) {
  std::remove(path.c_str());
  try {
    throw;
  } catch (const FormatError& e) {
    throw FormatError(label, reworded(e, path, label));
  } catch (const FileError& e) {
    throw FileError(label, reworded(e, path, label));
  }
}

void bind_errors(nb::module_& m) {
  // Registered base first: nanobind tries the most recently registered translator first, so a
  // FormatError is caught as a FormatError, not as its FileError base.
  auto error = nb::exception<Error>(m, "Error", PyExc_RuntimeError);
  auto file_error = nb::exception<FileError>(m, "FileError", error.ptr());
  nb::exception<FormatError>(m, "FormatError", file_error.ptr());
  nb::exception<ParameterError>(m, "ParameterError", error.ptr());
}

}  // namespace fhdrl::python

NB_MODULE(_core, m) {
  using namespace fhdrl::python;
  m.doc() = "fhdrl's C++ library: maps, frontiers, selectors, the simulator, exploration trials, "
            "the TD3 navigation env and the benchmark runner";
  bind_errors(m);
  bind_core(m);
  bind_frontier(m);
  bind_sim(m);
  bind_exploration(m);
  bind_learning(m);
  bind_vector_env(m);
  bind_explore_env(m);
  bind_benchmark(m);
}
