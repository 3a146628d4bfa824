#include <fhdrl/core/error.hpp>
#include <fhdrl/core/grid_line.hpp>
#include <fhdrl/planning/path_utils.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace fhdrl {

double path_length(const Path& path) {
  double total = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) total += (path[i] - path[i - 1]).norm();
  return total;
}

bool segment_clear(const Costmap& costmap, const Vec2& a, const Vec2& b, int cost_limit) {
  const GridGeometry& geo = costmap.geometry;
  auto clear = [&](Cell c) { return geo.contains(c) && static_cast<int>(costmap.at(c)) < cost_limit; };
  // The segment in cell units, and its end cell checked first (the cheap early exit).
  const double ax = (a.x() - geo.origin.x()) / geo.resolution;
  const double ay = (a.y() - geo.origin.y()) / geo.resolution;
  const double bx = (b.x() - geo.origin.x()) / geo.resolution;
  const double by = (b.y() - geo.origin.y()) / geo.resolution;
  if (!clear({static_cast<int>(std::floor(bx)), static_cast<int>(std::floor(by))})) return false;
  return walk_supercover(ax, ay, bx, by, clear);
}

Path simplify_path(const Path& path, const Costmap& costmap, int cost_limit) {
  if (path.size() <= 2) return path;
  Path out;
  out.push_back(path.front());
  std::size_t anchor = 0;
  while (anchor + 1 < path.size()) {
    std::size_t reach = anchor + 1;
    while (reach + 1 < path.size() && segment_clear(costmap, path[anchor], path[reach + 1], cost_limit)) ++reach;
    out.push_back(path[reach]);
    anchor = reach;
  }
  return out;
}

Path resample_path(const Path& path, double spacing) {
  require(std::isfinite(spacing) && spacing > 0.0, "resample_path spacing", "finite and > 0", spacing);
  Path out;
  if (path.empty()) return out;
  out.push_back(path.front());
  double carried = 0.0;  // arc length since the last emitted point
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec2 seg = path[i] - path[i - 1];
    const double len = seg.norm();
    double s = spacing - carried;
    while (s < len) {
      out.push_back(path[i - 1] + seg * (s / len));
      s += spacing;
    }
    carried = len - (s - spacing);
  }
  // The end is kept; a last sample a hair before it would only add a degenerate segment.
  if ((out.back() - path.back()).norm() > 1e-9 * std::max(1.0, spacing)) out.push_back(path.back());
  return out;
}

bool path_blocked(const std::vector<Cell>& cells, const Costmap& costmap, std::size_t from) {
  for (std::size_t i = from; i < cells.size(); ++i) {
    if (!costmap.geometry.contains(cells[i])) return true;
    const std::uint8_t v = costmap.at(cells[i]);
    if (v == Costmap::kInscribed || v == Costmap::kLethal) return true;
  }
  return false;
}

std::size_t nearest_path_index(const Path& path, const Vec2& p, std::size_t from, std::size_t window) {
  if (path.empty() || from >= path.size()) return path.empty() ? 0 : path.size() - 1;
  const std::size_t last = window >= path.size() - from ? path.size() : from + window;
  std::size_t best = from;
  double best_d2 = (path[from] - p).squaredNorm();
  for (std::size_t i = from + 1; i < last; ++i) {
    const double d2 = (path[i] - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  return best;
}

PathProjection project_onto_path(const Path& path, const Vec2& p, std::size_t from, std::size_t window) {
  PathProjection best;
  if (path.empty()) return best;
  from = std::min(from, path.size() - 1);
  best.segment = from;
  best.point = path[from];
  best.distance = (path[from] - p).norm();
  const std::size_t segments = path.size() - 1;
  const std::size_t last = window >= segments - from ? segments : from + window;
  for (std::size_t s = from; s < last; ++s) {
    const Vec2 d = path[s + 1] - path[s];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - path[s]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const Vec2 q = path[s] + t * d;
    const double dist = (q - p).norm();
    if (dist < best.distance) {
      best = {s, t, q, dist};
    }
  }
  return best;
}

CarrotPoint carrot_point(const Path& path, const Vec2& robot, double lookahead, std::size_t from,
                         std::size_t window) {
  CarrotPoint carrot;
  if (path.empty()) return carrot;
  if (path.size() == 1) return {path.front(), 0, true};
  const PathProjection proj = project_onto_path(path, robot, from, window);
  double left = std::max(0.0, lookahead);
  Vec2 at = proj.point;
  for (std::size_t s = proj.segment; s + 1 < path.size(); ++s) {
    const double to_end = (path[s + 1] - at).norm();
    if (left <= to_end && to_end > 0.0) {
      return {at + (path[s + 1] - at) * (left / to_end), s, false};
    }
    left -= to_end;
    at = path[s + 1];
  }
  return {path.back(), path.size() - 2, true};
}

double remaining_length(const Path& path, const Vec2& robot, std::size_t from, std::size_t window) {
  if (path.size() < 2) return 0.0;
  const PathProjection proj = project_onto_path(path, robot, from, window);
  double total = (path[proj.segment + 1] - proj.point).norm();
  for (std::size_t s = proj.segment + 1; s + 1 < path.size(); ++s) total += (path[s + 1] - path[s]).norm();
  return total;
}

}  // namespace fhdrl
