#pragma once
/// Everything a finished (or merged) run writes beside trials.csv.
#include <fhdrl/benchmark/reference_tour.hpp>
#include <fhdrl/benchmark/trials_csv.hpp>

#include <string>
#include <vector>

namespace fhdrl {

/// Writes DIR/table.md and table.csv, DIR/sweep.md and sweep.csv when the rows hold sweep methods,
/// and the figures (write_benchmark_figures) when `figures`. With `references` (may be null), also
/// DIR/reference.csv and the "dist ÷ reference" column of table.md. Throws FileError for an unwritable DIR.
void write_benchmark_reports(const std::vector<TrialRow>& rows, const std::string& out_dir, bool figures,
                             const std::vector<ReferenceRow>* references = nullptr);

}  // namespace fhdrl
