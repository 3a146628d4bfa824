#include <fhdrl/frontier/path_distance.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

namespace fhdrl {
namespace {

// The start cell, or the nearest traversable cell within the search radius (its straight-line
// distance in `seed_dist`).
std::optional<Cell> seed_cell(const Costmap& costmap, const Vec2& start, double start_search_radius_m,
                              double& seed_dist) {
  const GridGeometry& g = costmap.geometry;
  std::optional<Cell> seed;
  seed_dist = 0.0;
  const Cell s = g.cell_of(start);
  if (g.contains(s) && Costmap::traversable(costmap.at(s))) {
    seed = s;
  } else {
    const int n = static_cast<int>(std::ceil(start_search_radius_m / g.resolution)) + 1;
    double best = start_search_radius_m;
    for (int y = s.y - n; y <= s.y + n; ++y) {
      for (int x = s.x - n; x <= s.x + n; ++x) {
        const Cell c{x, y};
        if (!g.contains(c) || !Costmap::traversable(costmap.at(c))) continue;
        const double d = (g.center(c) - start).norm();
        if (d <= best && (!seed || d < best)) {
          best = d;
          seed = c;
        }
      }
    }
    seed_dist = best;
  }
  return seed;
}

}  // namespace

std::optional<Cell> PathDistanceField::compute(const Costmap& costmap, const Vec2& start,
                                               double start_search_radius_m) {
  return search(costmap, start, start_search_radius_m, nullptr);
}

std::optional<Cell> PathDistanceField::compute_until(const Costmap& costmap, const Vec2& start,
                                                     const std::vector<Cell>& targets, double start_search_radius_m) {
  return search(costmap, start, start_search_radius_m, &targets);
}

std::optional<Cell> PathDistanceField::search(const Costmap& costmap, const Vec2& start, double start_search_radius_m,
                                              const std::vector<Cell>* targets) {
  geometry_ = costmap.geometry;
  const GridGeometry& g = geometry_;
  dist_.assign(g.size(), kUnreachable);
  heap_.clear();
  if (g.size() == 0) return std::nullopt;

  double seed_dist = 0.0;
  const std::optional<Cell> seed = seed_cell(costmap, start, start_search_radius_m, seed_dist);
  if (!seed) return std::nullopt;
  pending_.clear();
  if (targets != nullptr) {
    for (const Cell& t : *targets)
      if (g.contains(t) && Costmap::traversable(costmap.at(t))) pending_.push_back(static_cast<std::uint32_t>(g.index(t)));
    std::sort(pending_.begin(), pending_.end());
    pending_.erase(std::unique(pending_.begin(), pending_.end()), pending_.end());
    if (pending_.empty()) return seed;
  }

  const auto greater = std::greater<std::pair<double, std::uint32_t>>();
  const std::size_t si = g.index(*seed);
  dist_[si] = seed_dist;
  heap_.emplace_back(seed_dist, static_cast<std::uint32_t>(si));
  const double straight = g.resolution;
  const double diagonal = std::sqrt(2.0) * g.resolution;
  const int w = g.width;
  const int h = g.height;
  const std::uint8_t* cost = costmap.data.data();
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), greater);
    const auto [d, idx] = heap_.back();
    heap_.pop_back();
    if (d > dist_[idx]) continue;  // a stale entry: lazy deletion keeps the heap a plain vector
    if (targets != nullptr) {
      const auto it = std::lower_bound(pending_.begin(), pending_.end(), idx);
      if (it != pending_.end() && *it == idx) {
        pending_.erase(it);
        if (pending_.empty()) break;
      }
    }
    const int x = static_cast<int>(idx % static_cast<std::uint32_t>(w));
    const int y = static_cast<int>(idx / static_cast<std::uint32_t>(w));
    const bool left = x > 0 && Costmap::traversable(cost[idx - 1]);
    const bool right = x + 1 < w && Costmap::traversable(cost[idx + 1]);
    const bool down = y > 0 && Costmap::traversable(cost[idx - w]);
    const bool up = y + 1 < h && Costmap::traversable(cost[idx + w]);
    auto relax = [&](std::size_t j, double step) {
      const double nd = d + step;
      if (nd < dist_[j]) {
        dist_[j] = nd;
        heap_.emplace_back(nd, static_cast<std::uint32_t>(j));
        std::push_heap(heap_.begin(), heap_.end(), greater);
      }
    };
    if (left) relax(idx - 1, straight);
    if (right) relax(idx + 1, straight);
    if (down) relax(idx - w, straight);
    if (up) relax(idx + w, straight);
    // Diagonals need both side cells free (and the target itself), so a path never cuts a corner.
    if (left && down && Costmap::traversable(cost[idx - w - 1])) relax(idx - w - 1, diagonal);
    if (right && down && Costmap::traversable(cost[idx - w + 1])) relax(idx - w + 1, diagonal);
    if (left && up && Costmap::traversable(cost[idx + w - 1])) relax(idx + w - 1, diagonal);
    if (right && up && Costmap::traversable(cost[idx + w + 1])) relax(idx + w + 1, diagonal);
  }
  return seed;
}

}  // namespace fhdrl
