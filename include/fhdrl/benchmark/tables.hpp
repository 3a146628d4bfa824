#pragma once
/// The paper-style comparison table of a run (methods x maps), as markdown beside the paper's
/// published numbers, and as CSV.
#include <fhdrl/benchmark/statistics.hpp>

#include <string>
#include <vector>

namespace fhdrl {

/// table.md: one block per quantity (distance, time, exploration rate, collisions, ratios to nf),
/// rows = methods, column groups = maps; the paper's numbers for scenario1..3 beside ours, labelled.
/// `with_reference` adds the column "dist ÷ reference" (MethodMapStats::distance_ratio_reference)
/// to the ratios block; without it the text is as before.
std::string table_markdown(const std::vector<MethodMapStats>& stats, const std::vector<std::string>& methods,
                           const std::vector<std::string>& maps, bool with_reference = false);
/// table.csv: one row per (method, map) with every statistic.
std::string table_csv(const std::vector<MethodMapStats>& stats);

}  // namespace fhdrl
