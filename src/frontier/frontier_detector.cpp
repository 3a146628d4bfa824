#include <fhdrl/frontier/frontier_detector.hpp>

#include <fhdrl/core/error.hpp>
#include <fhdrl/core/grid_line.hpp>
#include <fhdrl/frontier/frontier_cells.hpp>

#include "frontier/cluster_filters.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace fhdrl {

void FrontierConfig::validate() const {
  require(std::isfinite(min_size_m) && min_size_m >= 0.0, "FrontierConfig.min_size_m", "finite and >= 0",
          min_size_m);
  require(std::isfinite(goal_search_radius_m) && goal_search_radius_m >= 0.0, "FrontierConfig.goal_search_radius_m",
          "finite and >= 0", goal_search_radius_m);
  require(std::isfinite(start_search_radius_m) && start_search_radius_m >= 0.0,
          "FrontierConfig.start_search_radius_m", "finite and >= 0", start_search_radius_m);
  require(max_wall_contact_fraction >= 0.0 && max_wall_contact_fraction <= 1.0,
          "FrontierConfig.max_wall_contact_fraction", "in [0, 1]", max_wall_contact_fraction);
  require(std::isfinite(min_passage_m) && min_passage_m >= 0.0, "FrontierConfig.min_passage_m", "finite and >= 0",
          min_passage_m);
}

namespace frontier_detail {
namespace {

// How many of a cluster's cells have an occupied cell at most two cells away. Grazing lidar rays
// clear short runs of a wall's face, and the unknown inside of the wall then shows through as a
// "frontier" that hugs the wall and that no viewpoint can ever clear; real frontiers come near
// walls only at their ends, or where such a run joins them.
struct WallContact {
  std::size_t touching = 0;  ///< cells within two cells of an occupied cell
  std::size_t open = 0;      ///< the others
  double fraction() const {
    const std::size_t n = touching + open;
    return n == 0 ? 0.0 : static_cast<double>(touching) / static_cast<double>(n);
  }
};

// The cells carry kNearWallFlag in `mask` (set by the frontier-cell scan).
WallContact wall_contact(const GridGeometry& g, const std::uint8_t* mask, const std::vector<Cell>& cells) {
  WallContact contact;
  for (const Cell& c : cells) contact.touching += (mask[g.index(c)] & kNearWallFlag) != 0 ? 1 : 0;
  contact.open = cells.size() - contact.touching;
  return contact;
}

// A cluster that mostly hugs walls is a wall's inside, unless its cells away from any wall alone
// make a frontier of the minimum size: a real frontier that a run along a wall's face has joined (a
// corridor's far end seen down the corridor, whose faces grazing rays cleared). A frontier between
// two walls has two touching cells at each end, so of one just min_size_m long, min_size_m less four
// cells is open.
bool wall_interior(const GridGeometry& g, const std::uint8_t* mask, const std::vector<Cell>& cells,
                   const FrontierConfig& config) {
  if (config.max_wall_contact_fraction >= 1.0) return false;
  const double res = g.resolution;
  const WallContact contact = wall_contact(g, mask, cells);
  const double open_needed = std::max(config.min_size_m - 4.0 * res, res);
  return contact.fraction() > config.max_wall_contact_fraction &&
         static_cast<double>(contact.open) * res < open_needed - 1e-9;
}

bool touches_occupied(const OccupancyGrid& grid, Cell c) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const Cell n{c.x + dx, c.y + dy};
      if (grid.geometry.contains(n) && grid.is_occupied(n)) return true;
    }
  return false;
}

// Whether a short cluster is the frontier across a passage: nearly straight, a wall at each end.
bool spans_passage(const OccupancyGrid& grid, const std::vector<Cell>& cells) {
  const auto far_from = [&](Cell a) {
    Cell best = a;
    long best_d = -1;
    for (const Cell& c : cells) {
      const long d = static_cast<long>(c.x - a.x) * (c.x - a.x) + static_cast<long>(c.y - a.y) * (c.y - a.y);
      if (d > best_d) {
        best_d = d;
        best = c;
      }
    }
    return best;
  };
  const Cell a = far_from(cells.front()), b = far_from(a);
  const double ends = std::hypot(static_cast<double>(a.x - b.x), static_cast<double>(a.y - b.y)) + 1.0;
  return ends >= 0.8 * static_cast<double>(cells.size()) && touches_occupied(grid, a) && touches_occupied(grid, b);
}

}  // namespace

std::optional<Frontier> make_frontier(const OccupancyGrid& grid, const std::vector<Cell>& cells, long sum_x,
                                      long sum_y, const std::uint8_t* flags, const FrontierConfig& config) {
  const GridGeometry& g = grid.geometry;
  const double length = static_cast<double>(cells.size()) * g.resolution;
  if (length < config.min_size_m &&
      !(config.min_passage_m > 0.0 && length >= config.min_passage_m && spans_passage(grid, cells)))
    return std::nullopt;
  if (wall_interior(g, flags, cells, config)) return std::nullopt;
  Frontier f;
  const double count = static_cast<double>(cells.size());
  // Mean of the cell centres, from integer sums (exact for any realistic cluster).
  f.centroid = g.center({0, 0}) + g.resolution * Vec2(static_cast<double>(sum_x) / count,
                                                      static_cast<double>(sum_y) / count);
  f.cells = cells;
  double best = -1.0;
  for (const Cell& c : f.cells) {
    const double d2 = (g.center(c) - f.centroid).squaredNorm();
    if (d2 > best) {
      best = d2;
      f.farthest = g.center(c);
    }
  }
  f.radius_m = std::sqrt(best);
  f.length_m = length;
  return f;
}

}  // namespace frontier_detail

namespace {

// Whether the straight line between two cells crosses no lethal or unknown cell (Bresenham). A goal
// point must see its frontier: the nearest reachable cell to a frontier can lie on the far side of
// a wall, reachable only by a long detour, and the frontier is never seen from there.
bool in_sight(const Costmap& costmap, Cell a, Cell b) {
  return walk_bresenham(a, b, [&](Cell c) {
    const std::uint8_t v = costmap.at(c);
    return c == a || (v != Costmap::kLethal && v != Costmap::kNoInformation);
  });
}

}  // namespace

const std::vector<Frontier>& FrontierDetector::cluster(const OccupancyGrid& grid) {
  const GridGeometry& g = grid.geometry;
  frontier_detail::detect_flagged_frontier_cells(grid, mask_, cells_, config_.max_wall_contact_fraction < 1.0);
  frontiers_.clear();
  const int w = g.width;
  const int h = g.height;
  std::uint8_t* m = mask_.data();
  // Each cell not yet visited seeds a cluster, in row-major order.
  for (const Cell& seed : cells_) {
    const std::size_t i = g.index(seed);
    if ((m[i] & 3) != 1) continue;
    // BFS over 8-neighbours; the queue ends up holding exactly the cluster's cells. It stores cells,
    // not indices, so no division is needed per visited cell.
    queue_.resize(std::max<std::size_t>(queue_.size(), 16));
    queue_[0] = seed;
    std::size_t tail = 1;
    ++m[i];
    long sum_x = 0, sum_y = 0;
    for (std::size_t head = 0; head < tail; ++head) {
      // Its two fields read one by one: each load then gets its value forwarded from the one store
      // that wrote it a few cells ago (one 8-byte load over two 4-byte stores would stall).
      const Cell c{queue_[head].x, queue_[head].y};
      sum_x += c.x;
      sum_y += c.y;
      if (queue_.size() < tail + 9) queue_.resize(2 * queue_.size());
      Cell* const q = queue_.data();
      if (c.x > 0 && c.x + 1 < w && c.y > 0 && c.y + 1 < h) {
        // Away from the edges: the nine neighbours' "unvisited" tests gathered into one bit mask
        // without branches, then only the unvisited ones visited, in bit order: the same cells in
        // the same order as a test of each neighbour. Bytes are loaded and stored one at a time, so
        // that a load that meets the store of an earlier step gets its value forwarded (a wider load
        // over a narrower or shifted store stalls until the store retires).
        std::uint8_t* row = m + static_cast<std::size_t>(c.y - 1) * w + (c.x - 1);
        // Bit 3 dy + dx: neighbour (c.x - 1 + dx, c.y - 1 + dy) is unvisited.
        unsigned fresh = 0;
        for (int k = 0; k < 9; ++k) {
          const unsigned v = row[(k / 3) * w + k % 3];
          fresh |= ((v & 3) == 1 ? 1u : 0u) << k;
        }
        for (; fresh != 0; fresh &= fresh - 1) {
          const int k = __builtin_ctz(fresh);
          const int dy = k / 3, dx = k % 3;
          ++row[dy * w + dx];  // 1 -> 2, 5 -> 6: visited
          q[tail++] = Cell{c.x - 1 + dx, c.y - 1 + dy};
        }
        continue;
      }
      const int ya = std::max(c.y - 1, 0), yb = std::min(c.y + 1, h - 1);
      const int xa = std::max(c.x - 1, 0), xb = std::min(c.x + 1, w - 1);
      for (int ny = ya; ny <= yb; ++ny) {
        std::uint8_t* row = m + static_cast<std::size_t>(ny) * w;
        for (int nx = xa; nx <= xb; ++nx) {
          if ((row[nx] & 3) == 1) {
            ++row[nx];
            q[tail++] = Cell{nx, ny};
          }
        }
      }
    }
    queue_.resize(tail);
    if (auto f = frontier_detail::make_frontier(grid, queue_, sum_x, sum_y, m, config_))
      frontiers_.push_back(std::move(*f));
  }
  return frontiers_;
}

void FrontierDetector::assign_goals(std::vector<Frontier>& frontiers, const Costmap& costmap,
                                    const PathDistanceField& path_distances) const {
  const GridGeometry& g = costmap.geometry;
  const int n = static_cast<int>(std::ceil(config_.goal_search_radius_m / g.resolution));
  const double r2 = config_.goal_search_radius_m * config_.goal_search_radius_m;
  for (Frontier& f : frontiers) {
    f.goal.reset();
    f.goal_cell.reset();
    f.path_distance_m = PathDistanceField::kUnreachable;
    // The search is centred on the frontier cell nearest the centroid, not on the centroid: for a
    // straight frontier they coincide, but the centroid of a ring of frontier around a robot in
    // an open area is the robot itself (explore_lite's "goal at the robot's own position").
    Vec2 anchor = f.centroid;
    double anchor_d2 = std::numeric_limits<double>::infinity();
    for (const Cell& c : f.cells) {
      const double d2 = (g.center(c) - f.centroid).squaredNorm();
      if (d2 < anchor_d2) {
        anchor_d2 = d2;
        anchor = g.center(c);
      }
    }
    std::optional<Cell> best;
    double best_d2 = 0.0;
    const Cell anchor_cell = g.cell_of(anchor);
    auto consider = [&](Cell c, double limit2, bool need_sight) {
      if (!g.contains(c) || !Costmap::traversable(costmap.at(c))) return;
      if (!std::isfinite(path_distances.at(c))) return;
      const double d2 = (g.center(c) - anchor).squaredNorm();
      if (d2 > limit2) return;
      if ((!best || d2 < best_d2) && (!need_sight || in_sight(costmap, anchor_cell, c))) {
        best = c;
        best_d2 = d2;
      }
    };
    const Cell c0 = g.cell_of(anchor);
    for (int y = c0.y - n; y <= c0.y + n; ++y)
      for (int x = c0.x - n; x <= c0.x + n; ++x) consider({x, y}, r2, true);
    // A long curved frontier can have its centroid far inside unknown space; its own cells are free,
    // so they are the fallback before declaring it unreachable.
    if (!best)
      for (const Cell& c : f.cells) consider(c, std::numeric_limits<double>::infinity(), false);
    if (best) {
      f.goal_cell = best;
      f.goal = g.center(*best);
      f.path_distance_m = path_distances.at(*best);
    }
  }
}

std::vector<Frontier> FrontierDetector::detect(const OccupancyGrid& grid, const Costmap& costmap, const Pose2& robot) {
  assert(grid.geometry == costmap.geometry);
  return detect(cluster(grid), costmap, robot);
}

std::vector<Frontier> FrontierDetector::detect(std::vector<Frontier> clusters, const Costmap& costmap,
                                               const Pose2& robot) {
  path_distances_.compute(costmap, robot.position(), config_.start_search_radius_m);
  assign_goals(clusters, costmap, path_distances_);
  return clusters;
}

}  // namespace fhdrl
