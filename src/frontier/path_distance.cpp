#include <fhdrl/frontier/path_distance.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>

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

// What both searches start with: the traversable grid of `costmap` and the seed cell near `start`.
std::optional<Cell> PathDistanceField::prepare(const Costmap& costmap, const Vec2& start, double start_search_radius_m,
                                               double& seed_dist) {
  geometry_ = costmap.geometry;
  mark_traversable(costmap);
  seed_dist = 0.0;
  if (geometry_.size() == 0) return std::nullopt;
  return seed_cell(costmap, start, start_search_radius_m, seed_dist);
}

std::optional<Cell> PathDistanceField::compute(const Costmap& costmap, const Vec2& start,
                                               double start_search_radius_m) {
  double seed_dist = 0.0;
  const std::optional<Cell> seed = prepare(costmap, start, start_search_radius_m, seed_dist);
  if (seed) settle_by_buckets(padded(*seed), seed_dist, nullptr);
  return seed;
}

std::optional<Cell> PathDistanceField::compute_until(const Costmap& costmap, const Vec2& start,
                                                     const std::vector<Cell>& targets, double start_search_radius_m) {
  double seed_dist = 0.0;
  const std::optional<Cell> seed = prepare(costmap, start, start_search_radius_m, seed_dist);
  if (!seed) return std::nullopt;
  pending_.clear();
  for (const Cell& t : targets)
    if (geometry_.contains(t) && Costmap::traversable(costmap.at(t))) pending_.push_back(padded(t));
  if (!pending_.empty()) settle_by_buckets(padded(*seed), seed_dist, &pending_);
  return seed;
}

// One pass over the costmap into a grid with a blocked border: the search then needs neither
// bounds checks nor a division per cell, and the state byte doubles as "this label is valid", so
// the distances never need clearing.
void PathDistanceField::mark_traversable(const Costmap& costmap) {
  const GridGeometry& g = geometry_;
  padded_width_ = static_cast<std::size_t>(g.width) + 2;
  const std::size_t rows = static_cast<std::size_t>(g.height) + 2;
  state_.assign(padded_width_ * rows, kBlocked);
  if (dist_.size() < state_.size()) dist_.resize(state_.size());
  for (int y = 0; y < g.height; ++y) {
    const std::uint8_t* src = costmap.data.data() + static_cast<std::size_t>(y) * g.width;
    std::uint8_t* dst = state_.data() + (static_cast<std::size_t>(y) + 1) * padded_width_ + 1;
    for (int x = 0; x < g.width; ++x) dst[x] = Costmap::traversable(src[x]) ? kOpen : kBlocked;
  }
}

// Exact Dijkstra labels without a heap. Every step is at least one resolution long, so with buckets
// one resolution wide a cell's label can only be lowered by cells of earlier buckets; a bucket is
// therefore final once the buckets before it are done. Should rounding put a relaxed cell back into
// the bucket being processed, it is processed again later in the same pass (label correcting), so
// the labels are the least fixed point of d(j) = min_i fl(d(i) + step) — the values the heap's
// strict settle order gives, bit for bit, whatever order ties are taken in.
// With `pending`, the search stops after the first bucket that leaves every pending cell labelled no
// later than itself: later buckets only hold longer distances and cannot lower those labels.
void PathDistanceField::settle_by_buckets(std::size_t seed, double seed_dist, std::vector<std::size_t>* pending) {
  const double straight = geometry_.resolution;
  const double diagonal = std::sqrt(2.0) * geometry_.resolution;
  const double per_bucket = 1.0 / geometry_.resolution;
  const std::ptrdiff_t w = static_cast<std::ptrdiff_t>(padded_width_);
  std::uint8_t* state = state_.data();
  double* dist = dist_.data();
  auto bucket_of = [&](double d) { return static_cast<std::size_t>(d * per_bucket); };
  for (auto& b : buckets_) b.clear();
  std::size_t queued = 1;
  std::size_t current = bucket_of(seed_dist);
  state[seed] = kLabelled;
  dist[seed] = seed_dist;
  buckets_[current % kBuckets].push_back(static_cast<std::uint32_t>(seed));
  auto relax = [&](std::size_t j, double nd) {
    const std::uint8_t s = state[j];
    if (s == kBlocked || (s != kOpen && !(nd < dist[j]))) return;
    state[j] = kLabelled;  // an expanded cell whose label fell is expanded again
    dist[j] = nd;
    const std::size_t b = bucket_of(nd);
    assert(b >= current && b < current + kBuckets);
    buckets_[b % kBuckets].push_back(static_cast<std::uint32_t>(j));
    ++queued;
  };
  while (queued > 0) {
    std::vector<std::uint32_t>& bucket = buckets_[current % kBuckets];
    for (std::size_t k = 0; k < bucket.size(); ++k) {  // may grow while we walk it
      const std::size_t i = bucket[k];
      --queued;
      if (state[i] != kLabelled) continue;  // expanded already with this label
      const double d = dist[i];
      if (bucket_of(d) != current) continue;  // lowered into an earlier bucket since: done there
      state[i] = kExpanded;
      const bool left = state[i - 1] != kBlocked;
      const bool right = state[i + 1] != kBlocked;
      const bool down = state[i - w] != kBlocked;
      const bool up = state[i + w] != kBlocked;
      if (left) relax(i - 1, d + straight);
      if (right) relax(i + 1, d + straight);
      if (down) relax(i - w, d + straight);
      if (up) relax(i + w, d + straight);
      // Diagonals need both side cells free (and the target itself), so a path never cuts a corner.
      if (left && down) relax(i - w - 1, d + diagonal);
      if (right && down) relax(i - w + 1, d + diagonal);
      if (left && up) relax(i + w - 1, d + diagonal);
      if (right && up) relax(i + w + 1, d + diagonal);
    }
    bucket.clear();
    if (pending != nullptr && all_settled(*pending, current)) break;
    ++current;
  }
}

bool PathDistanceField::all_settled(std::vector<std::size_t>& pending, std::size_t done_bucket) const {
  const double per_bucket = 1.0 / geometry_.resolution;
  const auto settled = [&](std::size_t i) {
    return state_[i] >= kLabelled && static_cast<std::size_t>(dist_[i] * per_bucket) <= done_bucket;
  };
  pending.erase(std::remove_if(pending.begin(), pending.end(), settled), pending.end());
  return pending.empty();
}

}  // namespace fhdrl
