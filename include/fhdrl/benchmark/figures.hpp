#pragma once
/// The benchmark's figures, per map, from the per-trial directories of a run.
#include <fhdrl/benchmark/trials_csv.hpp>

#include <string>
#include <vector>

namespace fhdrl {

/// Writes DIR/figures/<map>_distance_by_time.png, <map>_rate_by_distance.png, <map>_rate_by_time.png
/// (mean over seeds on a common 200-point grid, shaded min-max) and <map>_paths.png (one panel per
/// method: seed 1 strong, the other seeds faint) from DIR/trials/<map>/<method>/seed_<n>/. Trials
/// without files (failed, or merged without them) are skipped, and so is the path figure of a
/// map whose YAML can no longer be read. Returns the files written.
std::vector<std::string> write_benchmark_figures(const std::vector<TrialRow>& rows, const std::string& out_dir);

}  // namespace fhdrl
