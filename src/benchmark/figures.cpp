#include <fhdrl/benchmark/figures.hpp>
#include <fhdrl/benchmark/statistics.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/csv.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/viz/map_image.hpp>
#include <fhdrl/viz/plots.hpp>

#include <algorithm>
#include <filesystem>
#include <map>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

// Columns of a numeric CSV with a header; unreadable files give none.
std::vector<std::vector<double>> read_columns(const std::string& path, std::size_t columns) {
  std::vector<std::vector<double>> out(columns);
  if (!fs::exists(path)) return out;
  try {
    const auto table = parse_csv(read_file(path));
    for (std::size_t i = 1; i < table.size(); ++i) {
      if (table[i].size() < columns) continue;
      for (std::size_t c = 0; c < columns; ++c) out[c].push_back(std::stod(table[i][c]));
    }
  } catch (const std::exception&) {
    return std::vector<std::vector<double>>(columns);
  }
  return out;
}

struct Timeline {
  std::vector<double> t, d, rate;
};

// The timelines of one map's trials that left files, per method, with the extent of all of them.
struct MapTimelines {
  std::map<std::string, std::vector<std::pair<std::uint64_t, Timeline>>> by_method;
  double t_max = 0.0, d_max = 0.0;
  std::string map_path;  ///< the YAML of the first trial that did not fail
};

MapTimelines read_map_timelines(const std::vector<TrialRow>& rows, const std::string& map, const std::string& out_dir) {
  MapTimelines m;
  for (const TrialRow& r : rows) {
    if (r.map != map || r.failed) continue;
    if (m.map_path.empty()) m.map_path = r.map_path;
    const auto cols = read_columns(trial_dir(out_dir, r.map, r.method, r.seed) + "/timeline.csv", 3);
    if (cols[0].empty()) continue;
    Timeline tl{cols[0], cols[1], cols[2]};
    m.t_max = std::max(m.t_max, tl.t.back());
    m.d_max = std::max(m.d_max, tl.d.back());
    m.by_method[r.method].emplace_back(r.seed, std::move(tl));
  }
  return m;
}

PlotSeries spread(const std::string& label, const std::vector<double>& grid, const std::vector<std::vector<double>>& curves) {
  PlotSeries s;
  s.label = label + " (n=" + std::to_string(curves.size()) + ")";
  s.x = grid;
  s.y_mean.assign(grid.size(), 0.0);
  s.y_low.assign(grid.size(), 1e300);
  s.y_high.assign(grid.size(), -1e300);
  for (const auto& c : curves)
    for (std::size_t i = 0; i < grid.size(); ++i) {
      s.y_mean[i] += c[i] / static_cast<double>(curves.size());
      s.y_low[i] = std::min(s.y_low[i], c[i]);
      s.y_high[i] = std::max(s.y_high[i], c[i]);
    }
  return s;
}

std::vector<double> linear_grid(double hi, int n = 200) {
  std::vector<double> g(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) g[static_cast<std::size_t>(i)] = hi * i / (n - 1);
  return g;
}

LinePlot map_plot(const std::string& map, const std::string& what, const char* x_label, const char* y_label,
                  bool bottom_right) {
  LinePlot p;
  p.title = map + ": " + what + " (mean over seeds, shaded min..max)";
  p.x_label = x_label;
  p.y_label = y_label;
  p.legend_bottom_right = bottom_right;  // rates climb fast and stay high; distance starts low
  return p;
}

// <map>_distance_by_time.png, <map>_rate_by_distance.png, <map>_rate_by_time.png.
void write_curve_figures(const std::string& map, const MapTimelines& m, const std::vector<std::string>& methods,
                         const std::string& fig_dir, std::vector<std::string>& written) {
  const std::vector<double> t_grid = linear_grid(std::max(1.0, m.t_max)), d_grid = linear_grid(std::max(0.1, m.d_max));
  LinePlot dist_t = map_plot(map, "distance by time", "simulated time (s)", "distance (m)", false);
  LinePlot rate_d = map_plot(map, "exploration rate by distance", "distance travelled (m)", "explored (%)", true);
  LinePlot rate_t = map_plot(map, "exploration rate by time", "simulated time (s)", "explored (%)", true);
  for (const std::string& method : methods) {
    const auto it = m.by_method.find(method);
    if (it == m.by_method.end()) continue;
    std::vector<std::vector<double>> dt, rd, rt;
    for (const auto& [seed, tl] : it->second) {
      dt.push_back(resample_series(tl.t, tl.d, t_grid));
      rd.push_back(resample_series(tl.d, tl.rate, d_grid));
      rt.push_back(resample_series(tl.t, tl.rate, t_grid));
    }
    dist_t.series.push_back(spread(method, t_grid, dt));
    rate_d.series.push_back(spread(method, d_grid, rd));
    rate_t.series.push_back(spread(method, t_grid, rt));
  }
  for (const auto& [plot, name] : {std::pair<const LinePlot*, const char*>{&dist_t, "distance_by_time"},
                                   {&rate_d, "rate_by_distance"},
                                   {&rate_t, "rate_by_time"}}) {
    const std::string path = fig_dir + "/" + map + "_" + name + ".png";
    write_png(render_line_plot(*plot), path);
    written.push_back(path);
  }
}

// One method's panel: the trajectories of its seeds, the lowest seed first (drawn strong).
PathPanel path_panel(const std::string& method, std::vector<std::pair<std::uint64_t, Timeline>> seeds,
                     const std::string& map, const std::string& out_dir) {
  std::sort(seeds.begin(), seeds.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  PathPanel panel;
  for (const auto& [seed, tl] : seeds) {
    const auto xy = read_columns(trial_dir(out_dir, map, method, seed) + "/trajectory.csv", 2);
    Path p;
    for (std::size_t i = 0; i < xy[0].size(); ++i) p.emplace_back(xy[0][i], xy[1][i]);
    panel.paths.push_back(std::move(p));
  }
  panel.title = method + ": seed " + std::to_string(seeds.front().first) +
                (seeds.size() > 1 ? " (+" + std::to_string(seeds.size() - 1) + " faint)" : "");
  return panel;
}

// <map>_paths.png, when the map's YAML can still be read.
void write_path_figure(const std::string& map, const MapTimelines& m, const std::vector<std::string>& methods,
                       const std::string& out_dir, const std::string& fig_dir, std::vector<std::string>& written) {
  if (m.map_path.empty() || !fs::exists(m.map_path)) return;
  const LoadedMap loaded = load_map(m.map_path);
  std::vector<PathPanel> panels;
  for (const std::string& method : methods) {
    const auto it = m.by_method.find(method);
    if (it != m.by_method.end()) panels.push_back(path_panel(method, it->second, map, out_dir));
  }
  if (panels.empty()) return;
  const std::string path = fig_dir + "/" + map + "_paths.png";
  write_png(render_path_panels(loaded.grid, panels), path);
  written.push_back(path);
}

}  // namespace

std::vector<std::string> write_benchmark_figures(const std::vector<TrialRow>& rows, const std::string& out_dir) {
  std::vector<std::string> written;
  const std::string fig_dir = out_dir + "/figures";
  fs::create_directories(fig_dir);
  const std::vector<std::string> methods = methods_in(rows);
  for (const std::string& map : maps_in(rows)) {
    const MapTimelines timelines = read_map_timelines(rows, map, out_dir);
    if (timelines.by_method.empty()) continue;
    write_curve_figures(map, timelines, methods, fig_dir, written);
    write_path_figure(map, timelines, methods, out_dir, fig_dir, written);
  }
  return written;
}

}  // namespace fhdrl
