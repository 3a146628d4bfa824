// "tour": instead of the best next frontier, the best order over all of them. Every reachable
// frontier's goal point is a viewpoint with its information gain; those worth a visit (gain >=
// tour_min_gain_m2, or all when none is) — the tour_max_viewpoints nearest by path — are ordered
// by an open tour from the robot, and the robot drives to the tour's first viewpoint.
//
// Costs: robot -> viewpoint is the detector's path distance plus a turn cost for the bearing off
// the robot's heading; viewpoint -> viewpoint, for each viewpoint's tour_neighbours nearest, is the
// path distance from a field bounded to those (PathDistanceField::compute_until) — or the octile
// distance when the straight line between them is clear — reused for tour_distance_reuse
// selections while both stay; the other pairs cost the way through the robot (an upper bound). Per selection that is at most one bounded field per new viewpoint,
// and a solve of O(2^n · n²) for n <= tour_exact_max, else O(n²) per local-search pass.
#include <fhdrl/core/grid_line.hpp>
#include <fhdrl/scoring/information_gain.hpp>
#include <fhdrl/scoring/tour.hpp>

#include "scoring/selector_support.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>

namespace fhdrl {
namespace {

using selector_support::kInf;
using selector_support::path_distance_of;
using selector_support::select_with;

struct PairDistance {
  double metres = kInf;
  int computed_at = 0;  ///< selection count when computed
};

class TourSelector final : public FrontierSelector {
 public:
  explicit TourSelector(const HeuristicConfig& c) : c_(c), gain_(InformationGainConfig{c.gain_range_m, c.gain_rays}) {}
  std::string name() const override { return "tour"; }

  Selection select(const std::vector<Frontier>& frontiers, const SelectionContext& ctx) const override {
    ++selections_;
    gain_.refresh(ctx.costmap);
    std::vector<double> gains(frontiers.size(), 0.0);
    for (std::size_t i = 0; i < frontiers.size(); ++i)
      if (frontiers[i].goal_cell) gains[i] = gain_.cached(ctx.costmap, *frontiers[i].goal_cell);
    const std::vector<std::size_t> stops = viewpoints(frontiers, gains, ctx);
    const TourCosts cost = costs(frontiers, stops, ctx);
    const OpenTour tour = solve_open_tour(cost, c_.tour_exact_max, warm_start(frontiers, stops));
    std::vector<double> h(frontiers.size(), kInf);
    std::vector<int> rank(frontiers.size(), -1);
    // h = the cost of the tour that starts at that viewpoint, less what every such tour shares with
    // the best one (its part after the first leg): the first stop's h is the cost of getting there,
    // on the scale of a nearest-frontier distance, so the loop's hysteresis means the same here.
    const double shared = tour.order.empty() ? 0.0 : tour.cost - cost[0][tour.order.front()];
    for (std::size_t p = 0; p < tour.order.size(); ++p) {
      const std::size_t f = stops[tour.order[p] - 1];
      h[f] = cost_starting_with(cost, tour, p) - shared;
      rank[f] = static_cast<int>(p);
    }
    previous_.clear();
    for (const int node : tour.order) previous_.push_back(*frontiers[stops[node - 1]].goal);
    std::size_t index = 0;
    Selection selection = select_with(frontiers, ctx, [&](const Frontier&) {
      FrontierScore s;
      s.gain_m2 = gains[index];
      if (rank[index] >= 0) s.tour_rank = rank[index];
      s.h = h[index];
      ++index;
      return s;
    });
    // The goal is the tour's first viewpoint, also where another start would tie with it.
    if (!tour.order.empty()) selection.chosen = stops[tour.order.front() - 1];
    return selection;
  }

 private:
  // Reachable frontiers worth a visit, nearest first, at most tour_max_viewpoints of them.
  std::vector<std::size_t> viewpoints(const std::vector<Frontier>& frontiers, const std::vector<double>& gains,
                                      const SelectionContext& ctx) const {
    std::vector<std::size_t> all, worth;
    for (std::size_t i = 0; i < frontiers.size(); ++i) {
      if (!frontiers[i].goal || !std::isfinite(path_distance_of(frontiers[i], ctx))) continue;
      all.push_back(i);
      if (gains[i] >= c_.tour_min_gain_m2) worth.push_back(i);
    }
    std::vector<std::size_t>& chosen = worth.empty() ? all : worth;
    std::stable_sort(chosen.begin(), chosen.end(), [&](std::size_t a, std::size_t b) {
      return path_distance_of(frontiers[a], ctx) < path_distance_of(frontiers[b], ctx);
    });
    if (chosen.size() > static_cast<std::size_t>(c_.tour_max_viewpoints)) chosen.resize(c_.tour_max_viewpoints);
    return chosen;
  }

  // Node 0 is the robot, node k the viewpoint of frontiers[stops[k - 1]].
  TourCosts costs(const std::vector<Frontier>& frontiers, const std::vector<std::size_t>& stops,
                  const SelectionContext& ctx) const {
    const std::size_t n = stops.size();
    TourCosts cost(n + 1, std::vector<double>(n + 1, 0.0));
    for (std::size_t k = 0; k < n; ++k) {
      const Frontier& f = frontiers[stops[k]];
      const Vec2 to = *f.goal - ctx.robot.position();
      const double turn = to.squaredNorm() > 0.0 ? std::abs(wrap_angle(std::atan2(to.y(), to.x()) - ctx.robot.yaw)) : 0.0;
      cost[0][k + 1] = path_distance_of(f, ctx) + c_.tour_turn_cost_m_per_rad * turn;
    }
    const GridGeometry& g = ctx.costmap.geometry;
    for (std::size_t a = 0; a < n; ++a) {
      const Cell from = *frontiers[stops[a]].goal_cell;
      std::vector<Cell> missing;
      for (const std::size_t b : nearest_stops(frontiers, stops, a)) {
        const Cell to = *frontiers[stops[b]].goal_cell;
        if (fresh(g, from, to)) continue;
        if (in_line_of_sight(ctx.costmap, from, to)) {
          pairs_[key(g, from, to)] = {octile_m(g, from, to), selections_};
        } else {
          missing.push_back(to);
        }
      }
      if (!missing.empty()) {
        field_.compute_until(ctx.costmap, g.center(from), missing);
        for (const Cell& to : missing) pairs_[key(g, from, to)] = {field_.at(to), selections_};
      }
    }
    // A pair neither stop counts among its nearest costs the way through the robot: an upper bound
    // that keeps the tour off long jumps it has not measured.
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        const auto it = pairs_.find(key(g, *frontiers[stops[a]].goal_cell, *frontiers[stops[b]].goal_cell));
        const double via_robot = path_distance_of(frontiers[stops[a]], ctx) + path_distance_of(frontiers[stops[b]], ctx);
        const double d = it != pairs_.end() ? it->second.metres : via_robot;
        cost[a + 1][b + 1] = cost[b + 1][a + 1] = std::isfinite(d) ? d : 1e6;  // a far detour, not a wall
      }
    forget_stale();
    return cost;
  }

  // The tour_neighbours stops nearest stop a as the crow flies: the pairs worth an exact distance
  // (a good tour's edges join near neighbours; the classic candidate lists of TSP heuristics).
  std::vector<std::size_t> nearest_stops(const std::vector<Frontier>& frontiers, const std::vector<std::size_t>& stops,
                                         std::size_t a) const {
    std::vector<std::size_t> others;
    for (std::size_t b = 0; b < stops.size(); ++b)
      if (b != a) others.push_back(b);
    const Vec2 p = *frontiers[stops[a]].goal;
    const std::size_t k = std::min<std::size_t>(others.size(), static_cast<std::size_t>(c_.tour_neighbours));
    std::partial_sort(others.begin(), others.begin() + static_cast<long>(k), others.end(), [&](std::size_t x, std::size_t y) {
      return (*frontiers[stops[x]].goal - p).squaredNorm() < (*frontiers[stops[y]].goal - p).squaredNorm();
    });
    others.resize(k);
    return others;
  }

  // Every cell the straight line between the two cell centres touches is traversable: the path
  // distance is then the octile distance (the 8-connected grid's staircase), no field needed.
  static bool in_line_of_sight(const Costmap& costmap, Cell a, Cell b) {
    const GridGeometry& g = costmap.geometry;
    return walk_supercover(a.x + 0.5, a.y + 0.5, b.x + 0.5, b.y + 0.5,
                           [&](Cell c) { return g.contains(c) && Costmap::traversable(costmap.at(c)); });
  }

  static double octile_m(const GridGeometry& g, Cell a, Cell b) {
    const int dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y);
    return g.resolution * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  }

  static std::pair<std::size_t, std::size_t> key(const GridGeometry& g, Cell a, Cell b) {
    const std::size_t i = g.index(a), j = g.index(b);
    return i < j ? std::make_pair(i, j) : std::make_pair(j, i);
  }

  bool fresh(const GridGeometry& g, Cell a, Cell b) const {
    const auto it = pairs_.find(key(g, a, b));
    return it != pairs_.end() && selections_ - it->second.computed_at < c_.tour_distance_reuse;
  }

  void forget_stale() const {
    for (auto it = pairs_.begin(); it != pairs_.end();)
      it = selections_ - it->second.computed_at >= c_.tour_distance_reuse ? pairs_.erase(it) : std::next(it);
  }

  // The last tour's order mapped onto this selection's nodes, when every node has a match within a
  // metre of a previous viewpoint (goal points shift a little as the map grows).
  std::vector<int> warm_start(const std::vector<Frontier>& frontiers, const std::vector<std::size_t>& stops) const {
    if (previous_.size() != stops.size()) return {};
    std::vector<int> order;
    std::vector<bool> used(stops.size(), false);
    for (const Vec2& p : previous_) {
      int best = -1;
      double best_d = 1.0;
      for (std::size_t k = 0; k < stops.size(); ++k) {
        const double d = (*frontiers[stops[k]].goal - p).norm();
        if (!used[k] && d < best_d) best = static_cast<int>(k), best_d = d;
      }
      if (best < 0) return {};
      used[best] = true;
      order.push_back(best + 1);
    }
    return order;
  }

  // The tour moved to start at position p: p first, then the others in tour order.
  static double cost_starting_with(const TourCosts& cost, const OpenTour& tour, std::size_t p) {
    if (p == 0) return tour.cost;
    const std::vector<int>& t = tour.order;
    const int node = t[p], prev = t[p - 1];
    double c = tour.cost - cost[prev][node] - cost[0][t[0]] + cost[0][node] + cost[node][t[0]];
    if (p + 1 < t.size()) c += cost[prev][t[p + 1]] - cost[node][t[p + 1]];
    return c;
  }

  HeuristicConfig c_;
  // Caches between selections: select() stays logically const.
  mutable InformationGain gain_;
  mutable PathDistanceField field_;
  mutable std::map<std::pair<std::size_t, std::size_t>, PairDistance> pairs_;
  mutable std::vector<Vec2> previous_;  ///< the last tour's viewpoints, in order
  mutable int selections_ = 0;
};

}  // namespace

std::unique_ptr<FrontierSelector> make_tour_selector(const HeuristicConfig& config) {
  return std::make_unique<TourSelector>(config);
}

}  // namespace fhdrl
