#include <fhdrl/benchmark/jobs.hpp>
#include <fhdrl/benchmark/statistics.hpp>

#include <algorithm>
#include <cmath>
#include <set>

namespace fhdrl {
namespace {

// The group of one (method, map) over the rows; trials == 0 when the rows hold none.
MethodMapStats group_stats(const std::vector<TrialRow>& rows, const std::string& method, const std::string& map) {
  MethodMapStats s;
  s.method = method;
  s.map = map;
  std::vector<double> d, t, e, c, m;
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
    if (r.time_s > 0.0) m.push_back(100.0 * r.dynamic_collisions / r.time_s);
  }
  s.distance_m = sample_stats(d);
  s.time_s = sample_stats(t);
  s.exploration_rate = sample_stats(e);
  s.collisions = sample_stats(c);
  s.moving_collisions_per_100s = sample_stats(m);
  return s;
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

const MethodMapStats* find_stats(const std::vector<MethodMapStats>& stats, const std::string& method,
                                 const std::string& map) {
  for (const MethodMapStats& s : stats)
    if (s.method == method && s.map == map) return &s;
  return nullptr;
}

std::vector<MethodMapStats> summarize_trials(const std::vector<TrialRow>& rows, const std::vector<std::string>& methods,
                                             const std::vector<std::string>& maps,
                                             const std::vector<ReferenceRow>* references) {
  std::vector<MethodMapStats> out;
  for (const std::string& method : methods)
    for (const std::string& map : maps) {
      MethodMapStats s = group_stats(rows, method, map);
      if (s.trials > 0) out.push_back(std::move(s));
    }
  for (MethodMapStats& s : out) {
    const MethodMapStats* nf = find_stats(out, "nf", s.map);
    if (!nf || nf->distance_m.n == 0 || s.distance_m.n == 0) continue;
    if (nf->distance_m.mean != 0.0) s.distance_ratio_nf = s.distance_m.mean / nf->distance_m.mean;
    if (nf->time_s.mean != 0.0) s.time_ratio_nf = s.time_s.mean / nf->time_s.mean;
  }
  if (references)
    for (MethodMapStats& s : out) {
      std::vector<double> ratios;
      for (const TrialRow& r : rows) {
        if (r.failed || r.method != s.method || r.map != s.map) continue;
        for (const ReferenceRow& ref : *references)
          if (ref.map == r.map && ref.seed == r.seed && ref.distance_m > 0.0) ratios.push_back(r.distance_m / ref.distance_m);
      }
      if (!ratios.empty()) s.distance_ratio_reference = sample_stats(ratios).mean;
    }
  return out;
}

}  // namespace fhdrl
