#include <fhdrl/benchmark/sweeps.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/io/csv.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace fhdrl {
namespace {

SweepAxis parse_axis(const std::string& part) {
  const auto eq = part.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ParameterError("--sweep", "expected NAME=V1:V2:... (NAME alpha, beta or gamma), got '" + part + "'");
  SweepAxis axis;
  axis.name = part.substr(0, eq);
  if (axis.name != "alpha" && axis.name != "beta" && axis.name != "gamma")
    throw ParameterError("--sweep", "unknown parameter '" + axis.name + "'; valid: alpha, beta, gamma");
  for (const std::string& v : split(part.substr(eq + 1), ':')) {
    try {
      std::size_t used = 0;
      axis.values.push_back(std::stod(v, &used));
      if (used != v.size()) throw std::invalid_argument(v);
    } catch (const std::exception&) {
      throw ParameterError("--sweep", axis.name + ": expected a number, got '" + v + "'");
    }
  }
  if (axis.values.empty()) throw ParameterError("--sweep", axis.name + ": needs at least one value");
  return axis;
}

// One sweep setting's trials, summed then averaged, and its two ranks.
struct SweepEntry {
  std::string method;
  HeuristicConfig h;
  double mean_time = 0.0, mean_distance = 0.0, mean_rate = 0.0;
  int trials = 0, short_trials = 0;
  std::map<std::string, std::pair<double, int>> map_time;  // sum, count

  int time_rank = 0, distance_rank = 0;
  /// Mean time on the map, or nullopt when the setting has no trial there.
  std::optional<double> map_mean_time(const std::string& map) const {
    const auto it = map_time.find(map);
    if (it == map_time.end()) return std::nullopt;
    return it->second.first / it->second.second;
  }
};

// The sweep settings of the rows, averaged; `maps` receives every map they ran on.
std::vector<SweepEntry> sweep_entries(const std::vector<TrialRow>& rows, double full_rate, std::vector<std::string>& maps) {
  std::map<std::string, SweepEntry> by;
  std::set<std::string> map_set;
  for (const TrialRow& r : rows) {
    const auto h = parse_sweep_method_name(r.method);
    if (!h) continue;
    SweepEntry& e = by[r.method];
    e.method = r.method;
    e.h = *h;
    ++e.trials;
    if (r.failed || !r.completed || r.exploration_rate < full_rate) ++e.short_trials;
    e.mean_time += r.time_s;
    e.mean_distance += r.distance_m;
    e.mean_rate += r.exploration_rate;
    auto& mt = e.map_time[r.map];
    mt.first += r.time_s;
    ++mt.second;
    map_set.insert(r.map);
  }
  maps.assign(map_set.begin(), map_set.end());
  std::vector<SweepEntry> out;
  for (auto& [name, e] : by) {
    e.mean_time /= e.trials;
    e.mean_distance /= e.trials;
    e.mean_rate /= e.trials;
    out.push_back(e);
  }
  return out;
}

// The entries in time-rank order, both ranks set.
std::vector<SweepEntry> rank_sweep(const std::vector<TrialRow>& rows, double full_rate, std::vector<std::string>& maps) {
  std::vector<SweepEntry> out = sweep_entries(rows, full_rate, maps);
  std::sort(out.begin(), out.end(), [](const SweepEntry& a, const SweepEntry& b) {
    return std::tie(a.short_trials, a.mean_distance, a.method) < std::tie(b.short_trials, b.mean_distance, b.method);
  });
  for (std::size_t i = 0; i < out.size(); ++i) out[i].distance_rank = static_cast<int>(i) + 1;
  // Fewest short trials first: a setting that stops early must not win on a truncated time.
  std::sort(out.begin(), out.end(), [](const SweepEntry& a, const SweepEntry& b) {
    return std::tie(a.short_trials, a.mean_time, a.method) < std::tie(b.short_trials, b.mean_time, b.method);
  });
  for (std::size_t i = 0; i < out.size(); ++i) out[i].time_rank = static_cast<int>(i) + 1;
  return out;
}

std::string star_if_first(int rank) { return rank == 1 ? " ★" : ""; }

std::string greek_setting(const HeuristicConfig& h) {
  return "α = " + format_general(h.alpha) + ", β = " + format_general(h.beta) + ", γ = " + format_general(h.gamma);
}

void markdown_row(std::ostringstream& md, const SweepEntry& e, const std::vector<std::string>& maps) {
  md << "| " << e.time_rank << star_if_first(e.time_rank) << " | " << e.distance_rank << star_if_first(e.distance_rank)
     << " | " << format_general(e.h.alpha) << " | " << format_general(e.h.beta) << " | " << format_general(e.h.gamma)
     << " | " << e.trials << " | " << e.short_trials << " | " << format_fixed(e.mean_time, 1) << " | "
     << format_fixed(e.mean_distance, 2) << " | " << format_fixed(e.mean_rate, 1) << " |";
  for (const std::string& m : maps) {
    const auto t = e.map_mean_time(m);
    md << " " << (t ? format_fixed(*t, 1) : "–") << " |";
  }
  md << "\n";
}

}  // namespace

std::vector<SweepAxis> parse_sweep(const std::string& text) {
  std::vector<SweepAxis> axes;
  for (const std::string& part : split(text, ',')) axes.push_back(parse_axis(part));
  if (axes.empty()) throw ParameterError("--sweep", "needs NAME=V1:V2:..., got '" + text + "'");
  return axes;
}

std::vector<BenchmarkMethod> sweep_methods(const std::vector<SweepAxis>& axes, const HeuristicConfig& base) {
  std::set<std::string> seen;
  for (const SweepAxis& a : axes)
    if (!seen.insert(a.name).second) throw ParameterError("--sweep", "parameter '" + a.name + "' given twice");
  std::vector<HeuristicConfig> settings{base};
  for (const SweepAxis& a : axes) {
    std::vector<HeuristicConfig> next;
    for (const HeuristicConfig& h : settings)
      for (const double v : a.values) {
        HeuristicConfig c = h;
        (a.name == "alpha" ? c.alpha : a.name == "beta" ? c.beta : c.gamma) = v;
        c.validate();
        next.push_back(c);
      }
    settings = next;
  }
  std::vector<BenchmarkMethod> out;
  std::set<std::string> names;
  for (const HeuristicConfig& h : settings) {
    const std::string name = sweep_method_name(h);
    if (names.insert(name).second) out.push_back({name, "fh", ControllerKind::Classical, h});
  }
  return out;
}

std::string sweep_method_name(const HeuristicConfig& h) {
  return "fh_a" + format_general(h.alpha) + "_b" + format_general(h.beta) + "_g" + format_general(h.gamma);
}

std::optional<HeuristicConfig> parse_sweep_method_name(const std::string& name) {
  double a = 0, b = 0, c = 0;
  int used = 0;
  if (std::sscanf(name.c_str(), "fh_a%lf_b%lf_g%lf%n", &a, &b, &c, &used) != 3 || used != static_cast<int>(name.size()))
    return std::nullopt;
  HeuristicConfig h;
  h.alpha = a;
  h.beta = b;
  h.gamma = c;
  return h;
}

bool has_sweep_rows(const std::vector<TrialRow>& rows) {
  return std::any_of(rows.begin(), rows.end(),
                     [](const TrialRow& r) { return parse_sweep_method_name(r.method).has_value(); });
}

std::string sweep_csv(const std::vector<TrialRow>& rows, double full_rate) {
  std::vector<std::string> maps;
  const std::vector<SweepEntry> ranked = rank_sweep(rows, full_rate, maps);
  std::vector<std::string> head{"time_rank", "distance_rank", "method", "alpha", "beta", "gamma", "trials", "short",
                                "mean_time_s", "mean_distance_m", "mean_rate"};
  for (const std::string& m : maps) head.push_back("time_" + m);
  std::string out = csv_row(head);
  for (const SweepEntry& e : ranked) {
    std::vector<std::string> row{std::to_string(e.time_rank), std::to_string(e.distance_rank), e.method,
                                 format_general(e.h.alpha), format_general(e.h.beta), format_general(e.h.gamma),
                                 std::to_string(e.trials), std::to_string(e.short_trials), format_general(e.mean_time),
                                 format_general(e.mean_distance), format_general(e.mean_rate)};
    for (const std::string& m : maps) {
      const auto t = e.map_mean_time(m);
      row.push_back(t ? format_general(*t) : "");
    }
    out += csv_row(row);
  }
  return out;
}

std::string sweep_markdown(const std::vector<TrialRow>& rows, double full_rate) {
  std::vector<std::string> maps;
  const std::vector<SweepEntry> ranked = rank_sweep(rows, full_rate, maps);
  std::ostringstream md;
  md << "# Heuristic sweep (selector fh, classical controller)\n\n"
     << "Ranked by mean simulated exploration time over all trials of a setting. `short` counts trials that "
        "failed, hit the time limit or stopped with less than "
     << format_fixed(full_rate, 0)
     << " % explored; in both rankings (time and `dist rank`, by mean distance) settings with fewer short "
        "trials rank first, so stopping early never wins. ★ marks the best.\n\n"
     << "| time rank | dist rank | α | β | γ | trials | short | mean time (s) | mean distance (m) | mean rate (%) |";
  for (const std::string& m : maps) md << " time " << m << " |";
  md << "\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|";
  for (std::size_t i = 0; i < maps.size(); ++i) md << "---:|";
  md << "\n";
  for (const SweepEntry& e : ranked) markdown_row(md, e, maps);
  if (!ranked.empty()) {
    const SweepEntry& best_t = ranked.front();
    const auto best_d = std::find_if(ranked.begin(), ranked.end(), [](const SweepEntry& e) { return e.distance_rank == 1; });
    md << "\nBest by time: " << greek_setting(best_t.h) << " (" << format_fixed(best_t.mean_time, 1) << " s).";
    if (best_d != ranked.end())
      md << " Best by distance: " << greek_setting(best_d->h) << " (" << format_fixed(best_d->mean_distance, 2) << " m).";
    md << "\n";
  }
  return md.str();
}

}  // namespace fhdrl
