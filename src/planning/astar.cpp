#include <fhdrl/core/error.hpp>
#include <fhdrl/planning/astar.hpp>
#include <fhdrl/planning/path_utils.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fhdrl {

void PlannerConfig::validate() const {
  require(std::isfinite(cost_weight) && cost_weight >= 0.0, "PlannerConfig.cost_weight", "finite and >= 0",
          cost_weight);
  require(std::isfinite(turn_clearance_m) && turn_clearance_m >= 0.0 && turn_clearance_m <= 10.0,
          "PlannerConfig.turn_clearance_m", "in [0, 10] m", turn_clearance_m);
  require(std::isfinite(turn_band_weight) && turn_band_weight >= 0.0 && turn_band_weight <= 1000.0,
          "PlannerConfig.turn_band_weight", "in [0, 1000]", turn_band_weight);
  require(std::isfinite(unknown_cost) && unknown_cost >= 0.0 && unknown_cost <= Costmap::kMaxInflated,
          "PlannerConfig.unknown_cost", "in [0, 252]", unknown_cost);
}

namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

// Octile distance in cells: exact for an empty grid, and every step multiplier is >= 1, so admissible.
double octile(Cell a, Cell b) {
  const double dx = std::abs(a.x - b.x);
  const double dy = std::abs(a.y - b.y);
  return std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy);
}

// Min-heap on f; among equal f prefer the deeper node, which expands far fewer ties on open grids.
struct HeapOrder {
  template <class E>
  bool operator()(const E& a, const E& b) const {
    if (a.f != b.f) return a.f > b.f;
    return a.g < b.g;
  }
};

}  // namespace

AStarPlanner::AStarPlanner(const PlannerConfig& config, const InflationConfig& inflation)
    : config_(config), inflation_(inflation) {
  config_.validate();
  inflation_.validate();
}

double AStarPlanner::tight_band_cost(double resolution) {
  if (resolution != band_resolution_) {
    band_resolution_ = resolution;
    band_cost_ = 256.0;
    if (config_.turn_band_weight > 0.0 && config_.turn_clearance_m > inflation_.inscribed_radius)
      band_cost_ = CostmapInflater::cost_at_distance(config_.turn_clearance_m / resolution, resolution, inflation_);
  }
  return band_cost_;
}

void AStarPlanner::prepare(std::size_t cells) {
  if (seen_stamp_.size() != cells) {
    seen_stamp_.assign(cells, 0);
    closed_stamp_.assign(cells, 0);
    g_.assign(cells, 0.0);
    parent_.assign(cells, -1);
    stamp_ = 0;
  }
  if (++stamp_ == 0) {  // wrapped: old stamps could alias the new one
    std::fill(seen_stamp_.begin(), seen_stamp_.end(), 0);
    std::fill(closed_stamp_.begin(), closed_stamp_.end(), 0);
    stamp_ = 1;
  }
  heap_.clear();
  expanded_ = 0;
}

double AStarPlanner::enter_cost(std::uint8_t from_cost, std::uint8_t to_cost) const {
  if (to_cost < Costmap::kInscribed) return to_cost;
  if (to_cost == Costmap::kNoInformation && config_.allow_unknown) return config_.unknown_cost;
  const bool from_passable =
      from_cost < Costmap::kInscribed || (from_cost == Costmap::kNoInformation && config_.allow_unknown);
  // Escaping the start's inscribed band: inscribed cells stay enterable at the highest passable cost.
  if (!from_passable && to_cost == Costmap::kInscribed) return Costmap::kMaxInflated;
  return -1.0;
}

bool AStarPlanner::search(const Costmap& costmap, Cell start, Cell goal) {
  const GridGeometry& geo = costmap.geometry;
  prepare(geo.size());
  const double res = geo.resolution;
  const double weight = config_.cost_weight / Costmap::kMaxInflated;
  const double band_cost = tight_band_cost(res);
  const double band_weight = config_.turn_band_weight;
  const auto start_index = static_cast<std::int32_t>(geo.index(start));
  const auto goal_index = static_cast<std::int32_t>(geo.index(goal));
  seen_stamp_[start_index] = stamp_;
  g_[start_index] = 0.0;
  parent_[start_index] = -1;
  heap_.push_back({octile(start, goal) * res, 0.0, start_index});

  bool found = false;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), HeapOrder{});
    const HeapEntry top = heap_.back();
    heap_.pop_back();
    if (closed_stamp_[top.index] == stamp_ || top.g > g_[top.index]) continue;  // stale entry
    closed_stamp_[top.index] = stamp_;
    ++expanded_;
    if (top.index == goal_index) {
      found = true;
      break;
    }
    const Cell c = geo.cell(static_cast<std::size_t>(top.index));
    const std::uint8_t here = costmap.data[top.index];
    for (int k = 0; k < 8; ++k) {
      const Cell n{c.x + kDx[k], c.y + kDy[k]};
      if (!geo.contains(n)) continue;
      const auto ni = static_cast<std::int32_t>(geo.index(n));
      if (closed_stamp_[ni] == stamp_) continue;
      const double cell_cost = enter_cost(here, costmap.data[ni]);
      if (cell_cost < 0.0) continue;
      double step = res;
      if (k >= 4) {
        if (enter_cost(here, costmap.at({n.x, c.y})) < 0.0 || enter_cost(here, costmap.at({c.x, n.y})) < 0.0) continue;
        step = res * kSqrt2;
      }
      const double g = top.g + step * (1.0 + weight * cell_cost + (cell_cost >= band_cost ? band_weight : 0.0));
      if (seen_stamp_[ni] == stamp_ && g >= g_[ni]) continue;
      seen_stamp_[ni] = stamp_;
      g_[ni] = g;
      parent_[ni] = top.index;
      heap_.push_back({g + octile(n, goal) * res, g, ni});
      std::push_heap(heap_.begin(), heap_.end(), HeapOrder{});
    }
  }
  return found;
}

void AStarPlanner::plan(const Costmap& costmap, Cell start, Cell goal, PlanResult& out) {
  out.cells.clear();
  out.path.clear();
  out.cost = 0.0;
  out.length_m = 0.0;
  const GridGeometry& geo = costmap.geometry;
  if (!geo.contains(start) || costmap.at(start) == Costmap::kLethal) {
    out.status = PlanResult::Status::StartBlocked;
    return;
  }
  if (!geo.contains(goal)) {
    out.status = PlanResult::Status::GoalBlocked;
    return;
  }
  if (start == goal) {
    out.status = PlanResult::Status::Ok;
    out.cells.push_back(start);
    out.path.push_back(geo.center(start));
    return;
  }
  const std::uint8_t goal_cost = costmap.at(goal);
  if (!(goal_cost < Costmap::kInscribed || (goal_cost == Costmap::kNoInformation && config_.allow_unknown))) {
    out.status = PlanResult::Status::GoalBlocked;
    return;
  }

  if (!search(costmap, start, goal)) {
    out.status = PlanResult::Status::NoPath;
    return;
  }
  const auto goal_index = static_cast<std::int32_t>(geo.index(goal));
  out.status = PlanResult::Status::Ok;
  out.cost = g_[goal_index];
  for (std::int32_t i = goal_index; i >= 0; i = parent_[i]) out.cells.push_back(geo.cell(static_cast<std::size_t>(i)));
  std::reverse(out.cells.begin(), out.cells.end());
  out.path.reserve(out.cells.size());
  for (const Cell& cell : out.cells) out.path.push_back(geo.center(cell));
  out.length_m = path_length(out.path);
}

void AStarPlanner::plan(const Costmap& costmap, const Vec2& start, const Vec2& goal, PlanResult& out) {
  const GridGeometry& geo = costmap.geometry;
  plan(costmap, geo.cell_of(start), geo.cell_of(goal), out);
  if (!out.ok()) return;
  if (out.path.size() == 1) {
    out.path.front() = start;
    out.path.push_back(goal);
  } else {
    out.path.front() = start;
    out.path.back() = goal;
  }
  out.length_m = path_length(out.path);
}

PlanResult AStarPlanner::plan(const Costmap& costmap, Cell start, Cell goal) {
  PlanResult out;
  plan(costmap, start, goal, out);
  return out;
}

PlanResult AStarPlanner::plan(const Costmap& costmap, const Vec2& start, const Vec2& goal) {
  PlanResult out;
  plan(costmap, start, goal, out);
  return out;
}

}  // namespace fhdrl
