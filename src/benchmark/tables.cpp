#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/benchmark_table.hpp>
#include <fhdrl/io/csv.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace fhdrl {
namespace {

std::string f(double v, int decimals = 2) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string g(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// The paper's simulation results (REFERENCE.md): distance m, time s on scenarios I-III.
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

const MethodMapStats* find(const std::vector<MethodMapStats>& stats, const std::string& method, const std::string& map) {
  for (const MethodMapStats& s : stats)
    if (s.method == method && s.map == map) return &s;
  return nullptr;
}

std::string method_label(const std::string& m) {
  if (m == "fh") return "fh (FH w/o DRL)";
  if (m == "fh-td3") return "fh-td3 (FH w/ DRL)";
  return m;
}

}  // namespace

SampleStats sample_stats(const std::vector<double>& values) {
  SampleStats s;
  s.n = static_cast<int>(values.size());
  if (values.empty()) return s;
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n > 1) {
    double sq = 0.0;
    for (const double v : values) sq += (v - s.mean) * (v - s.mean);
    s.stddev = std::sqrt(sq / (s.n - 1));
  }
  return s;
}

std::vector<std::string> methods_in(const std::vector<TrialRow>& rows) {
  std::set<std::string> present;
  for (const TrialRow& r : rows) present.insert(r.method);
  std::vector<std::string> out;
  for (const std::string& m : benchmark_method_names())
    if (present.erase(m)) out.push_back(m);
  out.insert(out.end(), present.begin(), present.end());
  return out;
}

std::vector<std::string> maps_in(const std::vector<TrialRow>& rows) {
  std::set<std::string> present;
  for (const TrialRow& r : rows) present.insert(r.map);
  return {present.begin(), present.end()};
}

std::vector<MethodMapStats> summarize_trials(const std::vector<TrialRow>& rows, const std::vector<std::string>& methods,
                                             const std::vector<std::string>& maps) {
  std::vector<MethodMapStats> out;
  for (const std::string& method : methods)
    for (const std::string& map : maps) {
      MethodMapStats s;
      s.method = method;
      s.map = map;
      std::vector<double> d, t, e, c;
      for (const TrialRow& r : rows) {
        if (r.method != method || r.map != map) continue;
        ++s.trials;
        if (r.failed) {
          ++s.failed;
          continue;
        }
        if (r.completed) ++s.completed;
        d.push_back(r.distance_m);
        t.push_back(r.time_s);
        e.push_back(r.exploration_rate);
        c.push_back(r.collisions);
      }
      if (s.trials == 0) continue;
      s.distance_m = sample_stats(d);
      s.time_s = sample_stats(t);
      s.exploration_rate = sample_stats(e);
      s.collisions = sample_stats(c);
      out.push_back(s);
    }
  for (MethodMapStats& s : out) {
    const MethodMapStats* nf = find(out, "nf", s.map);
    if (!nf || nf->distance_m.n == 0 || s.distance_m.n == 0) continue;
    if (nf->distance_m.mean != 0.0) s.distance_ratio_nf = s.distance_m.mean / nf->distance_m.mean;
    if (nf->time_s.mean != 0.0) s.time_ratio_nf = s.time_s.mean / nf->time_s.mean;
  }
  return out;
}

std::string table_markdown(const std::vector<MethodMapStats>& stats, const std::vector<std::string>& methods,
                           const std::vector<std::string>& maps) {
  std::ostringstream md;
  md << "# Exploration benchmark\n\n"
     << "Per method (rows) and map (column groups), over the trials that did not fail: avg, min, max and "
        "sample standard deviation σ. `n` = trials counted (completed/total, failed ones excluded from the "
        "statistics). Ratios are mean/mean against `nf` on the same map.\n\n";
  auto header = [&](const std::string& extra) {
    md << "| method |";
    for (const std::string& m : maps) md << " " << m << " avg | min | max | σ |";
    md << extra << "\n|---|";
    for (std::size_t i = 0; i < maps.size(); ++i) md << "---:|---:|---:|---:|";
    md << (extra.empty() ? "" : "---|") << "\n";
  };
  struct Quantity {
    const char* title;
    SampleStats MethodMapStats::*field;
    int decimals;
  };
  const Quantity quantities[] = {{"Distance travelled (m)", &MethodMapStats::distance_m, 2},
                                 {"Exploration time (simulated s)", &MethodMapStats::time_s, 1},
                                 {"Exploration rate (%)", &MethodMapStats::exploration_rate, 1},
                                 {"Collisions (contact episodes per trial)", &MethodMapStats::collisions, 2}};
  for (const Quantity& q : quantities) {
    md << "## " << q.title << "\n\n";
    header("");
    for (const std::string& method : methods) {
      md << "| " << method_label(method) << " |";
      for (const std::string& map : maps) {
        const MethodMapStats* s = find(stats, method, map);
        const SampleStats* v = s ? &(s->*q.field) : nullptr;
        if (!v || v->n == 0) {
          md << " – | – | – | – |";
        } else {
          md << " " << f(v->mean, q.decimals) << " | " << f(v->min, q.decimals) << " | " << f(v->max, q.decimals) << " | "
             << f(v->stddev, q.decimals) << " |";
        }
      }
      md << "\n";
    }
    md << "\n";
  }

  md << "## Trials and ratios to nf (mean/mean)\n\n| method |";
  for (const std::string& m : maps) md << " " << m << " n | dist/nf | time/nf |";
  md << "\n|---|";
  for (std::size_t i = 0; i < maps.size(); ++i) md << "---:|---:|---:|";
  md << "\n";
  for (const std::string& method : methods) {
    md << "| " << method_label(method) << " |";
    for (const std::string& map : maps) {
      const MethodMapStats* s = find(stats, method, map);
      if (!s) {
        md << " – | – | – |";
        continue;
      }
      md << " " << s->completed << "/" << s->trials << (s->failed ? " (" + std::to_string(s->failed) + " failed)" : "")
         << " | " << (s->distance_ratio_nf ? f(*s->distance_ratio_nf) : "–") << " | "
         << (s->time_ratio_nf ? f(*s->time_ratio_nf) : "–") << " |";
    }
    md << "\n";
  }
  md << "\n";

  std::vector<std::string> paper_maps;
  for (const std::string& m : maps)
    if (paper_scenario(m) >= 0) paper_maps.push_back(m);
  if (!paper_maps.empty()) {
    md << "## Ours beside the paper's (FH-DRL paper, simulation, 10 trials each — THE PAPER'S NUMBERS, not ours)\n\n"
       << "Mean distance (m) and time (s): `ours` from this run, `paper` as published. The paper's worlds are "
          "Gazebo scenes; ours are the project's scenario maps, so compare orderings and ratios, not absolute values.\n\n"
       << "| method |";
    for (const std::string& m : paper_maps) md << " " << m << " dist ours | dist paper | time ours | time paper |";
    md << "\n|---|";
    for (std::size_t i = 0; i < paper_maps.size(); ++i) md << "---:|---:|---:|---:|";
    md << "\n";
    for (const std::string& method : methods) {
      const PaperRow* p = paper_row(method);
      md << "| " << method_label(method) << " |";
      for (const std::string& map : paper_maps) {
        const int k = paper_scenario(map);
        const MethodMapStats* s = find(stats, method, map);
        const bool ours = s && s->distance_m.n > 0;
        md << " " << (ours ? f(s->distance_m.mean) : "–") << " | " << (p ? f(p->dist[k]) : "–") << " | "
           << (ours ? f(s->time_s.mean, 1) : "–") << " | " << (p ? f(p->time[k], 1) : "–") << " |";
      }
      md << "\n";
    }
    md << "\nThe paper reports exploration rates of 97.8–99.7 % for all methods.\n";
  }
  return md.str();
}

std::string table_csv(const std::vector<MethodMapStats>& stats) {
  std::string out = csv_row({"method", "map", "trials", "failed", "completed", "distance_avg", "distance_min", "distance_max",
                             "distance_sd", "time_avg", "time_min", "time_max", "time_sd", "rate_avg", "rate_min", "rate_max",
                             "rate_sd", "collisions_avg", "collisions_max", "distance_ratio_nf", "time_ratio_nf"});
  for (const MethodMapStats& s : stats) {
    auto four = [](const SampleStats& v, std::vector<std::string>& into) {
      for (const double x : {v.mean, v.min, v.max, v.stddev}) into.push_back(g(x));
    };
    std::vector<std::string> row{s.method, s.map, std::to_string(s.trials), std::to_string(s.failed), std::to_string(s.completed)};
    four(s.distance_m, row);
    four(s.time_s, row);
    four(s.exploration_rate, row);
    row.push_back(g(s.collisions.mean));
    row.push_back(g(s.collisions.max));
    row.push_back(s.distance_ratio_nf ? g(*s.distance_ratio_nf) : "");
    row.push_back(s.time_ratio_nf ? g(*s.time_ratio_nf) : "");
    out += csv_row(row);
  }
  return out;
}

std::vector<SweepAxis> parse_sweep(const std::string& text) {
  std::vector<SweepAxis> axes;
  std::stringstream parts(text);
  for (std::string part; std::getline(parts, part, ',');) {
    const auto eq = part.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ParameterError("--sweep", "expected NAME=V1:V2:... (NAME alpha, beta or gamma), got '" + part + "'");
    SweepAxis axis;
    axis.name = part.substr(0, eq);
    if (axis.name != "alpha" && axis.name != "beta" && axis.name != "gamma")
      throw ParameterError("--sweep", "unknown parameter '" + axis.name + "'; valid: alpha, beta, gamma");
    std::stringstream values(part.substr(eq + 1));
    for (std::string v; std::getline(values, v, ':');) {
      try {
        std::size_t used = 0;
        axis.values.push_back(std::stod(v, &used));
        if (used != v.size()) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        throw ParameterError("--sweep", axis.name + ": expected a number, got '" + v + "'");
      }
    }
    if (axis.values.empty()) throw ParameterError("--sweep", axis.name + ": needs at least one value");
    axes.push_back(axis);
  }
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
    if (names.insert(name).second) out.push_back({name, "fh", "classical", h});
  }
  return out;
}

std::string sweep_method_name(const HeuristicConfig& h) { return "fh_a" + g(h.alpha) + "_b" + g(h.beta) + "_g" + g(h.gamma); }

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

namespace {

struct SweepEntry {
  std::string method;
  HeuristicConfig h;
  double mean_time = 0.0, mean_distance = 0.0, mean_rate = 0.0;
  int trials = 0, short_trials = 0;
  std::map<std::string, std::pair<double, int>> map_time;  // sum, count
  int time_rank = 0, distance_rank = 0;
};

std::vector<SweepEntry> rank_sweep(const std::vector<TrialRow>& rows, double full_rate, std::vector<std::string>& maps) {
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

}  // namespace

std::string sweep_csv(const std::vector<TrialRow>& rows, double full_rate) {
  std::vector<std::string> maps;
  const std::vector<SweepEntry> ranked = rank_sweep(rows, full_rate, maps);
  std::vector<std::string> head{"time_rank", "distance_rank", "method", "alpha", "beta", "gamma", "trials", "short",
                                "mean_time_s", "mean_distance_m", "mean_rate"};
  for (const std::string& m : maps) head.push_back("time_" + m);
  std::string out = csv_row(head);
  for (const SweepEntry& e : ranked) {
    std::vector<std::string> row{std::to_string(e.time_rank), std::to_string(e.distance_rank), e.method, g(e.h.alpha), g(e.h.beta),
                                 g(e.h.gamma), std::to_string(e.trials), std::to_string(e.short_trials), g(e.mean_time),
                                 g(e.mean_distance), g(e.mean_rate)};
    for (const std::string& m : maps) {
      const auto it = e.map_time.find(m);
      row.push_back(it == e.map_time.end() ? "" : g(it->second.first / it->second.second));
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
     << f(full_rate, 0)
     << " % explored; in both rankings (time and `dist rank`, by mean distance) settings with fewer short "
        "trials rank first, so stopping early never wins. ★ marks the best.\n\n"
     << "| time rank | dist rank | α | β | γ | trials | short | mean time (s) | mean distance (m) | mean rate (%) |";
  for (const std::string& m : maps) md << " time " << m << " |";
  md << "\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|";
  for (std::size_t i = 0; i < maps.size(); ++i) md << "---:|";
  md << "\n";
  for (const SweepEntry& e : ranked) {
    md << "| " << e.time_rank << (e.time_rank == 1 ? " ★" : "") << " | " << e.distance_rank << (e.distance_rank == 1 ? " ★" : "")
       << " | " << g(e.h.alpha) << " | " << g(e.h.beta) << " | " << g(e.h.gamma) << " | " << e.trials << " | " << e.short_trials
       << " | " << f(e.mean_time, 1) << " | " << f(e.mean_distance) << " | " << f(e.mean_rate, 1) << " |";
    for (const std::string& m : maps) {
      const auto it = e.map_time.find(m);
      md << " " << (it == e.map_time.end() ? "–" : f(it->second.first / it->second.second, 1)) << " |";
    }
    md << "\n";
  }
  if (!ranked.empty()) {
    const auto best_d = std::find_if(ranked.begin(), ranked.end(), [](const SweepEntry& e) { return e.distance_rank == 1; });
    md << "\nBest by time: α = " << g(ranked.front().h.alpha) << ", β = " << g(ranked.front().h.beta)
       << ", γ = " << g(ranked.front().h.gamma) << " (" << f(ranked.front().mean_time, 1) << " s).";
    if (best_d != ranked.end())
      md << " Best by distance: α = " << g(best_d->h.alpha) << ", β = " << g(best_d->h.beta) << ", γ = " << g(best_d->h.gamma)
         << " (" << f(best_d->mean_distance) << " m).";
    md << "\n";
  }
  return md.str();
}

}  // namespace fhdrl
