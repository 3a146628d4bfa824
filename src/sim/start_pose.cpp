#include <fhdrl/core/error.hpp>
#include <fhdrl/sim/start_pose.hpp>
#include <fhdrl/sim/static_geometry.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace fhdrl {
namespace {

const char* state_name(CellState s) {
  switch (s) {
    case CellState::Free: return "free";
    case CellState::Occupied: return "occupied";
    case CellState::Unknown: return "unknown";
  }
  return "?";
}

// Distance from a point to the closed square [lo, lo + 1] along one axis, in cells.
double axis_gap(double p, double lo) { return std::max({0.0, lo - p, p - (lo + 1.0)}); }

// A row offset dy blocks cell x when a solid cell of row y + dy lies within hw = half_width[dy]
// columns of x, or, with the outside solid, when x - hw < 0 or x + hw >= w (the columns -1 and w
// act as solid cells then), or when row y + dy is outside the grid and the outside is solid. So
// with hd[x] the column distance from x to the nearest solid cell of its row (columns -1 and w
// included when the outside is solid), row y + dy blocks x exactly when hd[x] <= hw. Dist holds
// every distance up to w + 1 with one value to spare for "no solid cell in the row".
template <typename Dist>
void mark_footprint_free(const OccupancyGrid& grid, int reach, const std::vector<int>& half_width,
                         bool unknown_as_solid, std::vector<std::uint8_t>& mask) {
  const int w = grid.width(), h = grid.height();
  constexpr long kFar = std::numeric_limits<Dist>::max();  // no solid cell in the row
  std::vector<Dist> hd(grid.geometry.size());
  for (int y = 0; y < h; ++y) {
    Dist* row = &hd[static_cast<std::size_t>(y) * w];
    long last = unknown_as_solid ? -1 : -kFar;  // nearest solid column at or left of x
    for (int x = 0; x < w; ++x) {
      if (is_solid_cell(grid, {x, y}, unknown_as_solid)) last = x;
      row[x] = static_cast<Dist>(std::min<long>(x - last, kFar));
    }
    long next = unknown_as_solid ? w : kFar + w;  // nearest solid column at or right of x
    for (int x = w - 1; x >= 0; --x) {
      if (row[x] == 0) next = x;
      row[x] = static_cast<Dist>(std::min<long>(row[x], next - x));
    }
  }
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    std::fill(blocked.begin(), blocked.end(), 0);
    bool all = false;
    for (int dy = -reach; dy <= reach && !all; ++dy) {
      const int hw = half_width[dy + reach];
      if (hw < 0) continue;
      const int yy = y + dy;
      if (yy < 0 || yy >= h) {
        all = unknown_as_solid;
        continue;
      }
      // Distances are <= w + 1 < kFar or kFar itself, so capping hw below kFar changes nothing.
      const Dist limit = static_cast<Dist>(std::min<long>(hw, kFar - 1));
      const Dist* row = &hd[static_cast<std::size_t>(yy) * w];
      for (int x = 0; x < w; ++x) blocked[x] |= static_cast<std::uint8_t>(row[x] <= limit);
    }
    std::uint8_t* out = &mask[static_cast<std::size_t>(y) * w];
    for (int x = 0; x < w; ++x) out[x] = all ? 0 : static_cast<std::uint8_t>(blocked[x] ^ 1);
  }
}

}  // namespace

std::optional<std::string> pose_conflict(const OccupancyGrid& grid, const Pose2& pose, const RobotDescription& robot,
                                         double clearance_m, bool unknown_as_solid) {
  const GridGeometry& g = grid.geometry;
  const double radius = robot.circumscribed_radius() + clearance_m;
  const double rho = radius / g.resolution;
  const double px = (pose.x - g.origin.x()) / g.resolution;
  const double py = (pose.y - g.origin.y()) / g.resolution;
  if (!std::isfinite(px) || !std::isfinite(py)) return std::string("pose is not finite");
  const int x0 = static_cast<int>(std::floor(px - rho)), x1 = static_cast<int>(std::floor(px + rho));
  const int y0 = static_cast<int>(std::floor(py - rho)), y1 = static_cast<int>(std::floor(py + rho));
  // The centre's own cell first: "inside a wall" says more than "too close to one".
  const Cell centre{static_cast<int>(std::floor(px)), static_cast<int>(std::floor(py))};
  if (g.contains(centre) && is_solid_cell(grid, centre, unknown_as_solid)) {
    std::ostringstream why;
    why << "centre lies in " << state_name(grid.state(centre)) << " cell (" << centre.x << ", " << centre.y << ")";
    return why.str();
  }
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double gx = axis_gap(px, x), gy = axis_gap(py, y);
      if (gx * gx + gy * gy >= rho * rho) continue;
      std::ostringstream why;
      const Cell c{x, y};
      if (!g.contains(c)) {
        if (!unknown_as_solid) continue;
        why << "footprint disc of radius " << radius << " m reaches outside the map at cell (" << x << ", " << y
            << ")";
        return why.str();
      }
      if (!is_solid_cell(grid, c, unknown_as_solid)) continue;
      why << "footprint disc of radius " << radius << " m touches " << state_name(grid.state(c)) << " cell (" << x
          << ", " << y << ")";
      return why.str();
    }
  }
  return std::nullopt;
}

bool pose_is_free(const OccupancyGrid& grid, const Pose2& pose, const RobotDescription& robot, double clearance_m,
                  bool unknown_as_solid) {
  return !pose_conflict(grid, pose, robot, clearance_m, unknown_as_solid).has_value();
}

void footprint_free_mask(const OccupancyGrid& grid, double radius_m, bool unknown_as_solid,
                         std::vector<std::uint8_t>& mask) {
  const int w = grid.width(), h = grid.height();
  mask.assign(grid.geometry.size(), 0);
  if (w == 0 || h == 0) return;
  const double rho = radius_m / grid.geometry.resolution;
  // half_width[k] for row offset dy = k - reach: the largest |dx| whose cell square the disc
  // around a cell centre touches (-1: none in that row).
  const int reach = static_cast<int>(std::ceil(rho + 0.5));
  std::vector<int> half_width(2 * reach + 1, -1);
  for (int dy = -reach; dy <= reach; ++dy) {
    const double ey = std::max(0.0, std::abs(dy) - 0.5);
    if (ey >= rho) continue;
    const double span = std::sqrt(rho * rho - ey * ey);
    int dx = 0;
    while (std::max(0.0, dx + 0.5) < span) ++dx;  // square at dx+1 starts dx+0.5 from the centre
    half_width[dy + reach] = dx;
  }
  if (w < 0xFFFE)
    mark_footprint_free<std::uint16_t>(grid, reach, half_width, unknown_as_solid, mask);
  else
    mark_footprint_free<std::uint32_t>(grid, reach, half_width, unknown_as_solid, mask);
}

Pose2 random_start_pose(const OccupancyGrid& grid, const RobotDescription& robot, Rng& rng, double clearance_m,
                        bool unknown_as_solid) {
  robot.validate();
  require(std::isfinite(clearance_m) && clearance_m >= 0.0, "clearance_m", ">= 0 metres", clearance_m);
  const GridGeometry& g = grid.geometry;
  std::vector<std::uint8_t> mask;
  footprint_free_mask(grid, robot.circumscribed_radius() + clearance_m, unknown_as_solid, mask);

  // 4-connected components of the eroded free space; keep the largest (first found on ties).
  std::vector<int> label(g.size(), -1);
  std::vector<std::size_t> stack;
  int best_label = -1;
  std::size_t best_size = 0;
  int next_label = 0;
  for (std::size_t seed = 0; seed < g.size(); ++seed) {
    if (!mask[seed] || label[seed] >= 0) continue;
    std::size_t size = 0;
    stack.assign(1, seed);
    label[seed] = next_label;
    while (!stack.empty()) {
      const Cell c = g.cell(stack.back());
      stack.pop_back();
      ++size;
      const Cell around[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
      for (const Cell n : around) {
        if (!g.contains(n)) continue;
        const std::size_t i = g.index(n);
        if (mask[i] && label[i] < 0) {
          label[i] = next_label;
          stack.push_back(i);
        }
      }
    }
    if (size > best_size) {
      best_size = size;
      best_label = next_label;
    }
    ++next_label;
  }
  if (best_label < 0) {
    std::ostringstream os;
    os << "random_start_pose: no cell fits a footprint disc of radius " << robot.circumscribed_radius() + clearance_m
       << " m in the " << g.width << "x" << g.height << " map";
    throw Error(os.str());
  }
  std::uint64_t k = rng.uniform_int(best_size);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (label[i] != best_label) continue;
    if (k-- == 0) {
      const Vec2 p = g.center(g.cell(i));
      return {p.x(), p.y(), rng.uniform(-M_PI, M_PI)};
    }
  }
  throw Error("random_start_pose: internal sampling error");  // unreachable: k < best_size
}

}  // namespace fhdrl
