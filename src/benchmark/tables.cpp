#include <fhdrl/benchmark/tables.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/io/csv.hpp>

#include <sstream>

namespace fhdrl {
namespace {

// The paper's simulation results (docs/design/references.md, "The paper's simulation results table"): distance m, time s on scenarios I-III.
struct PaperRow {
  const char* method;
  double dist[3];
  double time[3];
};
const PaperRow kPaper[] = {
    {"nf", {15.47, 83.90, 210.7}, {135.3, 542.7, 2610.9}},
    {"cfe", {22.16, 91.69, 268.3}, {123.1, 545.5, 1552.9}},
    {"gdae", {16.96, 78.61, 211.4}, {153.5, 880.6, 1251.9}},
    {"fh", {13.15, 69.48, 163.9}, {71.2, 352.7, 889.2}},
    {"fh-td3", {16.66, 76.75, 175.8}, {81.3, 325.1, 785.3}},
};

int paper_scenario(const std::string& map) {
  for (int i = 0; i < 3; ++i)
    if (map == "scenario" + std::to_string(i + 1)) return i;
  return -1;
}

const PaperRow* paper_row(const std::string& method) {
  for (const PaperRow& r : kPaper)
    if (method == r.method) return &r;
  return nullptr;
}

std::string method_label(const std::string& m) {
  if (m == "fh") return "fh (FH w/o DRL)";
  if (m == "fh-td3") return "fh-td3 (FH w/ DRL)";
  return m;
}

// A markdown header row "| method | <map><group> ...<extra>" and its alignment row, `group_columns`
// right-aligned columns per map.
void table_header(std::ostringstream& md, const std::vector<std::string>& maps, const std::string& group,
                  int group_columns) {
  md << "| method |";
  for (const std::string& m : maps) md << " " << m << group;
  md << "\n|---|";
  for (std::size_t i = 0; i < maps.size(); ++i)
    for (int c = 0; c < group_columns; ++c) md << "---:|";
  md << "\n";
}

struct Quantity {
  const char* title;
  SampleStats MethodMapStats::*field;
  int decimals;
};

// "## title", then per method avg | min | max | σ on every map.
void quantity_block(std::ostringstream& md, const Quantity& q, const std::vector<MethodMapStats>& stats,
                    const std::vector<std::string>& methods, const std::vector<std::string>& maps) {
  md << "## " << q.title << "\n\n";
  table_header(md, maps, " avg | min | max | σ |", 4);
  for (const std::string& method : methods) {
    md << "| " << method_label(method) << " |";
    for (const std::string& map : maps) {
      const MethodMapStats* s = find_stats(stats, method, map);
      const SampleStats* v = s ? &(s->*q.field) : nullptr;
      if (!v || v->n == 0) {
        md << " – | – | – | – |";
      } else {
        md << " " << format_fixed(v->mean, q.decimals) << " | " << format_fixed(v->min, q.decimals) << " | "
           << format_fixed(v->max, q.decimals) << " | " << format_fixed(v->stddev, q.decimals) << " |";
      }
    }
    md << "\n";
  }
  md << "\n";
}

std::string optional_fixed(const std::optional<double>& v) { return v ? format_fixed(*v, 2) : "–"; }

// Completed/total trials (and failed ones) with the mean/mean ratios to nf, per map.
// With the reference, also the mean per-seed ratio to the full-knowledge reference tour.
void ratio_block(std::ostringstream& md, const std::vector<MethodMapStats>& stats, const std::vector<std::string>& methods,
                 const std::vector<std::string>& maps, bool with_reference) {
  md << "## Trials and ratios to nf (mean/mean)\n\n";
  if (with_reference)
    md << "`dist ÷ reference`: the mean over seeds of the trial's distance / the full-knowledge reference tour's "
          "distance from the same start (reference.csv). The reference is an upper bound on the optimal watchman "
          "route (a heuristic route that knew the map), not a lower bound, so a ratio below 1 can happen.\n\n";
  if (with_reference)
    table_header(md, maps, " n | dist/nf | time/nf | dist ÷ reference |", 4);
  else
    table_header(md, maps, " n | dist/nf | time/nf |", 3);
  for (const std::string& method : methods) {
    md << "| " << method_label(method) << " |";
    for (const std::string& map : maps) {
      const MethodMapStats* s = find_stats(stats, method, map);
      if (!s) {
        md << (with_reference ? " – | – | – | – |" : " – | – | – |");
        continue;
      }
      md << " " << s->completed << "/" << s->trials << (s->failed ? " (" + std::to_string(s->failed) + " failed)" : "")
         << " | " << optional_fixed(s->distance_ratio_nf) << " | " << optional_fixed(s->time_ratio_nf) << " |";
      if (with_reference) md << " " << optional_fixed(s->distance_ratio_reference) << " |";
    }
    md << "\n";
  }
  md << "\n";
}

// Our mean distance and time beside the paper's on the maps named scenario1..3 (nothing for none).
void paper_block(std::ostringstream& md, const std::vector<MethodMapStats>& stats, const std::vector<std::string>& methods,
                 const std::vector<std::string>& maps) {
  std::vector<std::string> paper_maps;
  for (const std::string& m : maps)
    if (paper_scenario(m) >= 0) paper_maps.push_back(m);
  if (paper_maps.empty()) return;
  md << "## Ours beside the paper's (FH-DRL paper, simulation, 10 trials each — THE PAPER'S NUMBERS, not ours)\n\n"
     << "Mean distance (m) and time (s): `ours` from this run, `paper` as published. The paper's worlds are "
        "Gazebo scenes; ours are the project's scenario maps, so compare orderings and ratios, not absolute values.\n\n";
  table_header(md, paper_maps, " dist ours | dist paper | time ours | time paper |", 4);
  for (const std::string& method : methods) {
    const PaperRow* p = paper_row(method);
    md << "| " << method_label(method) << " |";
    for (const std::string& map : paper_maps) {
      const int k = paper_scenario(map);
      const MethodMapStats* s = find_stats(stats, method, map);
      const bool ours = s && s->distance_m.n > 0;
      md << " " << (ours ? format_fixed(s->distance_m.mean, 2) : "–") << " | " << (p ? format_fixed(p->dist[k], 2) : "–")
         << " | " << (ours ? format_fixed(s->time_s.mean, 1) : "–") << " | " << (p ? format_fixed(p->time[k], 1) : "–")
         << " |";
    }
    md << "\n";
  }
  md << "\nThe paper reports exploration rates of 97.8–99.7 % for all methods.\n";
}

}  // namespace

std::string table_markdown(const std::vector<MethodMapStats>& stats, const std::vector<std::string>& methods,
                           const std::vector<std::string>& maps, bool with_reference) {
  std::ostringstream md;
  md << "# Exploration benchmark\n\n"
     << "Per method (rows) and map (column groups), over the trials that did not fail: avg, min, max and "
        "sample standard deviation σ. `n` = trials counted (completed/total, failed ones excluded from the "
        "statistics). Ratios are mean/mean against `nf` on the same map.\n\n";
  const Quantity quantities[] = {{"Distance travelled (m)", &MethodMapStats::distance_m, 2},
                                 {"Exploration time (simulated s)", &MethodMapStats::time_s, 1},
                                 {"Exploration rate (%)", &MethodMapStats::exploration_rate, 1},
                                 {"Collisions (contact episodes per trial)", &MethodMapStats::collisions, 2},
                                 {"Collisions with moving obstacles per 100 simulated s", &MethodMapStats::moving_collisions_per_100s, 2}};
  for (const Quantity& q : quantities) quantity_block(md, q, stats, methods, maps);
  ratio_block(md, stats, methods, maps, with_reference);
  paper_block(md, stats, methods, maps);
  return md.str();
}

std::string table_csv(const std::vector<MethodMapStats>& stats) {
  std::string out = csv_row({"method", "map", "trials", "failed", "completed", "distance_avg", "distance_min", "distance_max",
                             "distance_sd", "time_avg", "time_min", "time_max", "time_sd", "rate_avg", "rate_min", "rate_max",
                             "rate_sd", "collisions_avg", "collisions_max", "distance_ratio_nf", "time_ratio_nf",
                             "moving_collisions_per_100s_avg", "moving_collisions_per_100s_max"});
  const auto four = [](const SampleStats& v, std::vector<std::string>& into) {
    for (const double x : {v.mean, v.min, v.max, v.stddev}) into.push_back(format_general(x));
  };
  for (const MethodMapStats& s : stats) {
    std::vector<std::string> row{s.method, s.map, std::to_string(s.trials), std::to_string(s.failed), std::to_string(s.completed)};
    four(s.distance_m, row);
    four(s.time_s, row);
    four(s.exploration_rate, row);
    row.push_back(format_general(s.collisions.mean));
    row.push_back(format_general(s.collisions.max));
    row.push_back(s.distance_ratio_nf ? format_general(*s.distance_ratio_nf) : "");
    row.push_back(s.time_ratio_nf ? format_general(*s.time_ratio_nf) : "");
    row.push_back(format_general(s.moving_collisions_per_100s.mean));
    row.push_back(format_general(s.moving_collisions_per_100s.max));
    out += csv_row(row);
  }
  return out;
}

}  // namespace fhdrl
