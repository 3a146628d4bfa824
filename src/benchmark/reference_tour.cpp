#include <fhdrl/benchmark/reference_tour.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/grid_line.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/exploration/explorable_area.hpp>
#include <fhdrl/exploration/trial.hpp>
#include <fhdrl/frontier/path_distance.hpp>
#include <fhdrl/io/csv.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/planning/inflation.hpp>
#include <fhdrl/scoring/tour.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <queue>
#include <thread>
#include <tuple>
#include <utility>

namespace fhdrl {
namespace {

// What the lidar sees from a point: the explorable cells its rays enter within range, each once
// per view. Rays stop at the first cell that is not free, as the simulated lidar's do.
class ViewCaster {
 public:
  ViewCaster(const OccupancyGrid& ground_truth, const std::vector<std::uint8_t>& explorable,
             const ReferenceTourConfig& config)
      : geometry_(ground_truth.geometry),
        explorable_(explorable),
        free_(ground_truth.data.size()),
        seen_(ground_truth.data.size(), 0),
        range_(config.lidar_range_m) {
    for (std::size_t i = 0; i < free_.size(); ++i)
      free_[i] = OccupancyGrid::classify(ground_truth.data[i]) == CellState::Free;
    for (int k = 0; k < config.lidar_rays; ++k) {
      const double a = 2.0 * M_PI * k / config.lidar_rays;
      directions_.emplace_back(std::cos(a), std::sin(a));
    }
  }

  /// Calls visit(index) once for every explorable cell seen from `origin` (map frame, metres).
  template <typename Visit>
  void view(const Vec2& origin, Visit&& visit) {
    const Cell start = geometry_.cell_of(origin);
    if (!geometry_.contains(start) || !free_[geometry_.index(start)]) return;
    if (++epoch_ == 0) {  // wrapped: forget every stamp
      std::fill(seen_.begin(), seen_.end(), 0);
      epoch_ = 1;
    }
    for (const auto& [dx, dy] : directions_) {
      GridRay ray = GridRay::in_metres(geometry_, origin.x(), origin.y(), dx, dy, start);
      for (;;) {
        if (!geometry_.contains(ray.cell)) break;
        const std::size_t i = geometry_.index(ray.cell);
        if (!free_[i]) break;
        if (explorable_[i] && seen_[i] != epoch_) {
          seen_[i] = epoch_;
          visit(i);
        }
        if (ray.exit_t() >= range_) break;
        ray.advance();
      }
    }
  }

 private:
  GridGeometry geometry_;
  const std::vector<std::uint8_t>& explorable_;
  std::vector<std::uint8_t> free_;
  std::vector<std::uint32_t> seen_;  // epoch of the view that last saw the cell
  std::uint32_t epoch_ = 0;
  std::vector<std::pair<double, double>> directions_;
  double range_;
};

// One candidate per lattice block of side `step` cells among the cells reachable from the start:
// the one farthest from obstacles (lowest cost), then nearest the block centre, so that a narrow
// corridor between lattice lines still gets candidates.
std::vector<Cell> viewpoint_candidates(const Costmap& costmap, const PathDistanceField& field, int step) {
  const GridGeometry& g = costmap.geometry;
  const int blocks_x = (g.width + step - 1) / step, blocks_y = (g.height + step - 1) / step;
  std::vector<long> best(static_cast<std::size_t>(blocks_x) * blocks_y, -1);
  std::vector<std::pair<int, double>> best_key(best.size());
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const Cell c{x, y};
      if (!std::isfinite(field.at(c))) continue;
      const int bx = x / step, by = y / step;
      const double ox = x + 0.5 - (bx * step + 0.5 * step), oy = y + 0.5 - (by * step + 0.5 * step);
      const std::pair<int, double> key{costmap.at(c), ox * ox + oy * oy};
      const std::size_t b = static_cast<std::size_t>(by) * blocks_x + bx;
      if (best[b] < 0 || key < best_key[b]) {
        best[b] = static_cast<long>(g.index(c));
        best_key[b] = key;
      }
    }
  std::vector<Cell> out;
  for (const long i : best)
    if (i >= 0) out.push_back(g.cell(static_cast<std::size_t>(i)));
  return out;
}

struct Cover {
  std::vector<std::size_t> chosen;  ///< candidate indices, in the order they were picked
  std::size_t covered = 0;          ///< explorable cells seen by the start or a chosen viewpoint
};

// Greedy set cover, lazily: a candidate's gain only shrinks as cells get covered, so a gain
// recomputed (by recasting) that still tops the queue is the true maximum. Then the viewpoints
// the others made redundant are dropped, latest (smallest gain) first.
Cover greedy_cover(const OccupancyGrid& ground_truth, const ExplorableArea& area, const ReferenceTourConfig& reference,
                   const std::vector<Cell>& candidates, const Vec2& start, std::size_t target_cells) {
  const GridGeometry& g = ground_truth.geometry;
  ViewCaster caster(ground_truth, area.mask(), reference);
  std::vector<std::uint32_t> seen_by(g.size(), 0);  // views (start included) that see each cell
  Cover out;
  std::size_t& covered = out.covered;
  std::vector<std::size_t>& chosen = out.chosen;
  const auto add_view = [&](const Vec2& p) {
    caster.view(p, [&](std::size_t i) {
      if (seen_by[i]++ == 0) ++covered;
    });
  };
  const auto gain_of = [&](const Vec2& p) {
    std::size_t n = 0;
    caster.view(p, [&](std::size_t i) { n += seen_by[i] == 0; });
    return n;
  };
  add_view(start);
  using Entry = std::pair<std::size_t, long>;  // (gain, -candidate): ties go to the lower candidate
  std::priority_queue<Entry> queue;
  if (covered < target_cells)
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const std::size_t gain = gain_of(g.center(candidates[k]));
      if (gain > 0) queue.emplace(gain, -static_cast<long>(k));
    }
  while (covered < target_cells && !queue.empty()) {
    const std::size_t k = static_cast<std::size_t>(-queue.top().second);
    queue.pop();
    const std::size_t gain = gain_of(g.center(candidates[k]));
    if (gain == 0) continue;
    if (!queue.empty() && gain < queue.top().first) {
      queue.emplace(gain, -static_cast<long>(k));
      continue;
    }
    add_view(g.center(candidates[k]));
    chosen.push_back(k);
  }
  for (std::size_t r = chosen.size(); r-- > 0;) {
    const Vec2 p = g.center(candidates[chosen[r]]);
    std::size_t only_here = 0;
    caster.view(p, [&](std::size_t i) { only_here += seen_by[i] == 1; });
    if (covered - only_here < target_cells) continue;
    caster.view(p, [&](std::size_t i) { covered -= --seen_by[i] == 0; });
    chosen.erase(chosen.begin() + static_cast<long>(r));
  }
  return out;
}

// Path distances between every two nodes, from one field per node bounded to the others.
TourCosts node_costs(const Costmap& costmap, PathDistanceField& field, const std::vector<Vec2>& nodes,
                     const std::vector<Cell>& node_cells) {
  TourCosts cost(nodes.size(), std::vector<double>(nodes.size(), 0.0));
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    field.compute_until(costmap, nodes[i], node_cells);
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      const double d = i == j ? 0.0 : field.at(node_cells[j]);
      if (!std::isfinite(d)) throw Error("reference_tour: a viewpoint is unreachable from another (a bug)");
      cost[i][j] = d;
    }
  }
  return cost;
}

}  // namespace

void ReferenceTourConfig::validate() const {
  require(std::isfinite(viewpoint_spacing_m) && viewpoint_spacing_m > 0.0, "viewpoint_spacing_m", "> 0 metres",
          viewpoint_spacing_m);
  require(std::isfinite(coverage_target) && coverage_target > 0.0 && coverage_target <= 1.0, "coverage_target",
          "in (0, 1]", coverage_target);
  require(std::isfinite(lidar_range_m) && lidar_range_m > 0.0, "lidar_range_m", "> 0 metres", lidar_range_m);
  require(lidar_rays >= 1, "lidar_rays", ">= 1", lidar_rays);
  require(std::isfinite(top_speed_mps) && top_speed_mps > 0.0, "top_speed_mps", "> 0 m/s", top_speed_mps);
}

ReferenceTourConfig reference_tour_config(const ExplorationConfig& config) {
  ReferenceTourConfig r;
  r.lidar_range_m = config.sim.lidar.range_max;
  r.lidar_rays = config.sim.lidar.beams;
  r.top_speed_mps = config.sim.robot.max_v;
  return r;
}

ReferenceTour reference_tour(const OccupancyGrid& ground_truth, const ExplorationConfig& config, const Pose2& start,
                             const ReferenceTourConfig& reference) {
  reference.validate();
  const GridGeometry& g = ground_truth.geometry;
  // throws for a start in a wall
  const ExplorableArea area(ground_truth, start, config.inflation, config.sim.treat_unknown_as_solid);
  const Costmap costmap = inflate(solid_ground_truth(ground_truth, config.sim.treat_unknown_as_solid), config.inflation);
  PathDistanceField field;
  const std::optional<Cell> start_cell = field.compute(costmap, start.position());
  if (!start_cell) throw ParameterError("start", "no traversable cell near the start");

  const int step = std::max(1, static_cast<int>(std::lround(reference.viewpoint_spacing_m / g.resolution)));
  const std::vector<Cell> candidates = viewpoint_candidates(costmap, field, step);

  ReferenceTour out;
  out.candidates = candidates.size();
  out.explorable_cells = area.cell_count();
  const std::size_t target_cells = static_cast<std::size_t>(
      std::ceil(reference.coverage_target * static_cast<double>(area.cell_count()) - 1e-9));

  const Cover cover = greedy_cover(ground_truth, area, reference, candidates, start.position(), target_cells);
  const std::vector<std::size_t>& chosen = cover.chosen;
  const std::size_t covered = cover.covered;
  out.covered_cells = covered;
  out.covered_fraction =
      area.cell_count() > 0 ? static_cast<double>(covered) / static_cast<double>(area.cell_count()) : 1.0;
  out.reached_target = covered >= target_cells;

  // Node 0 the start, then the viewpoints; costs are path distances over the costmap.
  std::vector<Vec2> nodes{start.position()};
  std::vector<Cell> node_cells{*start_cell};
  for (const std::size_t k : chosen) {
    nodes.push_back(g.center(candidates[k]));
    node_cells.push_back(candidates[k]);
  }
  const TourCosts cost = node_costs(costmap, field, nodes, node_cells);
  const OpenTour tour = solve_open_tour(cost);
  out.exact_order = tour.exact || nodes.size() <= 2;
  out.distance_m = tour.cost;
  out.time_s = out.distance_m / reference.top_speed_mps;
  out.viewpoints.push_back(start.position());
  for (const int n : tour.order) out.viewpoints.push_back(nodes[static_cast<std::size_t>(n)]);
  return out;
}

std::vector<ReferenceRow> benchmark_references(const std::vector<TrialRow>& rows, const ExplorationConfig& config,
                                               int jobs) {
  std::map<std::pair<std::string, std::uint64_t>, std::string> keys;  // (map, seed) -> map path
  for (const TrialRow& r : rows) keys.emplace(std::make_pair(r.map, r.seed), r.map_path);
  const std::vector<std::pair<std::pair<std::string, std::uint64_t>, std::string>> todo(keys.begin(), keys.end());
  std::vector<ReferenceRow> out(todo.size());
  const ReferenceTourConfig reference = reference_tour_config(config);
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr error;
  const auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < todo.size();) {
      try {
        const auto& [key, path] = todo[i];
        const LoadedMap map = load_map(path);
        const Pose2 start = default_start_pose(map.grid, config, key.second);
        const ReferenceTour tour = reference_tour(map.grid, config, start, reference);
        out[i] = {key.first, key.second, tour.distance_m, tour.time_s, static_cast<int>(tour.viewpoints.size())};
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(todo.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

std::string reference_csv(const std::vector<ReferenceRow>& rows) {
  std::string out = csv_row({"map", "seed", "reference_distance_m", "reference_time_s", "viewpoints"});
  for (const ReferenceRow& r : rows)
    out += csv_row({r.map, std::to_string(r.seed), format_fixed(r.distance_m, 3), format_fixed(r.time_s, 2),
                    std::to_string(r.viewpoints)});
  return out;
}

}  // namespace fhdrl
