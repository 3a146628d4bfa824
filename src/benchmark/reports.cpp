#include <fhdrl/benchmark/figures.hpp>
#include <fhdrl/benchmark/reports.hpp>
#include <fhdrl/benchmark/statistics.hpp>
#include <fhdrl/benchmark/sweeps.hpp>
#include <fhdrl/benchmark/tables.hpp>
#include <fhdrl/io/atomic_file.hpp>

namespace fhdrl {

void write_benchmark_reports(const std::vector<TrialRow>& rows, const std::string& out_dir, bool figures,
                             const std::vector<ReferenceRow>* references) {
  const auto methods = methods_in(rows);
  const auto maps = maps_in(rows);
  const auto stats = summarize_trials(rows, methods, maps, references);
  if (references) write_file_atomically(out_dir + "/reference.csv", reference_csv(*references));
  write_file_atomically(out_dir + "/table.md", table_markdown(stats, methods, maps, references != nullptr));
  write_file_atomically(out_dir + "/table.csv", table_csv(stats));
  if (has_sweep_rows(rows)) {
    write_file_atomically(out_dir + "/sweep.md", sweep_markdown(rows));
    write_file_atomically(out_dir + "/sweep.csv", sweep_csv(rows));
  }
  if (figures) write_benchmark_figures(rows, out_dir);
}

}  // namespace fhdrl
