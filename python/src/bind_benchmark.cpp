// The benchmark's pieces fhdrl.bench composes: methods, the trial list, one trial job, trials.csv.
#include "bindings.hpp"

#include <fhdrl/benchmark/jobs.hpp>
#include <fhdrl/benchmark/run_settings.hpp>
#include <fhdrl/benchmark/runner.hpp>
#include <fhdrl/benchmark/trials_csv.hpp>
#include <fhdrl/core/error.hpp>

#include <algorithm>

#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

namespace fhdrl::python {

namespace {

void bind_rows(nb::module_& m) {
  nb::class_<TrialRow>(m, "TrialRow", "One line of trials.csv.")
      .def_ro("map", &TrialRow::map)
      .def_ro("method", &TrialRow::method)
      .def_ro("seed", &TrialRow::seed)
      .def_ro("map_path", &TrialRow::map_path)
      .def_ro("selector", &TrialRow::selector)
      .def_ro("controller", &TrialRow::controller)
      .def_ro("failed", &TrialRow::failed)
      .def_ro("completed", &TrialRow::completed)
      .def_ro("end_reason", &TrialRow::end_reason)
      .def_ro("time_s", &TrialRow::time_s)
      .def_ro("distance_m", &TrialRow::distance_m)
      .def_ro("exploration_rate", &TrialRow::exploration_rate)
      .def_ro("collisions", &TrialRow::collisions)
      .def_ro("dynamic_collisions", &TrialRow::dynamic_collisions)
      .def_ro("goals", &TrialRow::goals)
      .def_ro("blacklisted", &TrialRow::blacklisted)
      .def_ro("recoveries", &TrialRow::recoveries)
      .def_ro("wall_s", &TrialRow::wall_s)
      .def_ro("error", &TrialRow::error)
      .def_prop_ro("key", [](const TrialRow& r) { return trial_key(r); })
      .def("csv_line", &trial_csv_line, "The row as trials.csv writes it (with a newline).");
  m.def("trial_csv_header", &trial_csv_header);
  m.def("parse_trial_csv_line", [](const std::string& line) {
    const auto rows = parse_trials_csv(trial_csv_header() + line, "line");
    if (rows.size() != 1) throw FormatError("line", "expected one trials.csv row");
    return rows.front();
  }, nb::arg("line"), "The row of one trials.csv line (FormatError when malformed).");
  m.def("read_trials_csv", [](const std::string& path) { return read_trials_csv(path); }, nb::arg("path"));
  nb::class_<TrialsCsvWriter>(m, "TrialsCsvWriter", "Appends rows to DIR/trials.csv, one write(2) per row.")
      .def(nb::init<const std::string&>(), nb::arg("path"))
      .def("append", &TrialsCsvWriter::append, nb::arg("row"));
}

void bind_jobs(nb::module_& m) {
  nb::class_<TrialJob>(m, "TrialJob", "One (map, method, seed) to run.")
      .def_ro("map", &TrialJob::map)
      .def_ro("map_path", &TrialJob::map_path)
      .def_prop_ro("method", [](const TrialJob& j) { return j.method.name; })
      .def_prop_ro("selector", [](const TrialJob& j) { return j.method.selector; })
      .def_prop_ro("controller", [](const TrialJob& j) { return std::string(to_string(j.method.controller)); })
      .def_ro("seed", &TrialJob::seed)
      .def_prop_ro("key", [](const TrialJob& j) { return trial_key(j); });
  m.def("benchmark_method_names", &benchmark_method_names, "The paper's six methods in table order.");
  m.def("plan_trials",
        [](const std::vector<std::string>& maps, const std::vector<std::string>& methods, const std::vector<std::uint64_t>& seeds) {
          std::vector<BenchmarkMethod> chosen;
          for (const auto& name : methods) chosen.push_back(benchmark_method(name));
          std::vector<TrialJob> jobs;
          for (const TrialJob& j : plan_trials(maps, chosen, 1))
            for (std::uint64_t seed : seeds) jobs.push_back(TrialJob{j.map, j.map_path, j.method, seed});
          std::sort(jobs.begin(), jobs.end(), [](const TrialJob& a, const TrialJob& b) { return trial_key(a) < trial_key(b); });
          return jobs;
        },
        nb::arg("maps"), nb::arg("methods"), nb::arg("seeds"),
        "Every (map, method, seed), sorted, as fhdrl_bench plans them; ParameterError for an unknown method or two "
        "maps with one stem.");
  m.def("run_trial_job",
        [](const TrialJob& job, const ExplorationConfig& config, const std::string& out_dir, const std::string& weights) {
          nb::gil_scoped_release release;
          return run_trial_job(job, config, out_dir, weights);
        },
        nb::arg("job"), nb::arg("config"), nb::arg("out_dir"), nb::arg("weights") = "",
        "Runs one trial, writes DIR/trials/<map>/<method>/seed_<n>/ and returns its row (a failure is a failed "
        "row, never an exception). The GIL is released.");
  m.def("run_settings_text", &run_settings_text, nb::arg("config_path"), nb::arg("time_limit_s"), nb::arg("weights"));
  m.def("check_run_settings", &check_run_settings, nb::arg("out_dir"), nb::arg("settings"));
  m.def("trial_dir", &trial_dir, nb::arg("out_dir"), nb::arg("map"), nb::arg("method"), nb::arg("seed"));
}

}  // namespace

void bind_benchmark(nb::module_& m) {
  bind_rows(m);
  bind_jobs(m);
}

}  // namespace fhdrl::python
