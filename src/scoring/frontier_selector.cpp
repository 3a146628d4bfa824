#include <fhdrl/scoring/frontier_selector.hpp>

#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>
#include "scoring/selector_support.hpp"
#include <fhdrl/scoring/distance_score.hpp>
#include <fhdrl/scoring/occupancy_score.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fhdrl {
namespace {

using selector_support::kInf;
using selector_support::path_distance_of;
using selector_support::select_with;

class FhSelector final : public FrontierSelector {
 public:
  explicit FhSelector(const HeuristicConfig& c) : c_(c) {}
  std::string name() const override { return "fh"; }
  Selection select(const std::vector<Frontier>& frontiers, const SelectionContext& ctx) const override {
    return select_with(frontiers, ctx, [&](const Frontier& f) {
      FrontierScore s;
      const double d = (f.centroid - ctx.robot.position()).norm();
      s.D = distance_score(d, c_.alpha, c_.beta);
      s.O = occupancy_score(f, ctx.costmap);
      s.h = c_.gamma * *s.D + (1.0 - c_.gamma) * *s.O;
      return s;
    });
  }

 private:
  HeuristicConfig c_;
};

// The paper's h with d = path distance to the goal point instead of the straight line: does the
// formula work once distance means travel?
class FhPathSelector final : public FrontierSelector {
 public:
  explicit FhPathSelector(const HeuristicConfig& c) : c_(c) {}
  std::string name() const override { return "fh-path"; }
  Selection select(const std::vector<Frontier>& frontiers, const SelectionContext& ctx) const override {
    return select_with(frontiers, ctx, [&](const Frontier& f) {
      FrontierScore s;
      const double d = path_distance_of(f, ctx);
      s.D = std::isfinite(d) ? distance_score(d, c_.alpha, c_.beta) : 1.0;
      s.O = occupancy_score(f, ctx.costmap);
      s.h = c_.gamma * *s.D + (1.0 - c_.gamma) * *s.O;
      return s;
    });
  }

 private:
  HeuristicConfig c_;
};

// explore_lite's frontierCost (m-explore-ros2 frontier_search.cpp) on the harness's frontiers:
// potential_scale · min_distance · resolution − gain_scale · cells · resolution, min_distance the
// straight line from the centre of the robot's cell to the nearest frontier cell's centre, metres
// (so the distance term carries resolution twice, as that code does). Frontiers of fewer than
// min_frontier_size / resolution cells are never chosen.
class ExploreLiteSelector final : public FrontierSelector {
 public:
  explicit ExploreLiteSelector(const HeuristicConfig& c) : c_(c) {}
  std::string name() const override { return "explore-lite"; }
  Selection select(const std::vector<Frontier>& frontiers, const SelectionContext& ctx) const override {
    const GridGeometry& g = ctx.costmap.geometry;
    const Vec2 reference = g.center(g.cell_of(ctx.robot.position()));
    return select_with(frontiers, ctx, [&](const Frontier& f) {
      FrontierScore s;
      const double size_m = static_cast<double>(f.cells.size()) * g.resolution;
      if (f.cells.empty() || size_m < c_.explore_lite_min_frontier_size_m) {
        s.h = kInf;
        return s;
      }
      double d2 = kInf;
      for (const Cell& c : f.cells) d2 = std::min(d2, (g.center(c) - reference).squaredNorm());
      s.h = c_.explore_lite_potential_scale * std::sqrt(d2) * g.resolution - c_.explore_lite_gain_scale * size_m;
      return s;
    });
  }

 private:
  HeuristicConfig c_;
};

class FhAsCodedSelector final : public FrontierSelector {
 public:
  explicit FhAsCodedSelector(const HeuristicConfig& c) : c_(c) {}
  std::string name() const override { return "fh-as-coded"; }
  Selection select(const std::vector<Frontier>& frontiers, const SelectionContext& ctx) const override {
    const GridGeometry& g = ctx.costmap.geometry;
    return select_with(frontiers, ctx, [&](const Frontier& f) {
      FrontierScore s;
      double d2 = kInf;
      for (const Cell& c : f.cells) d2 = std::min(d2, (g.center(c) - ctx.robot.position()).squaredNorm());
      s.D = distance_score(f.cells.empty() ? 0.0 : std::sqrt(d2), c_.alpha, c_.beta);
      s.O = occupancy_term_as_coded(f, ctx.costmap) / std::cosh(static_cast<double>(f.cells.size()) / 1.6);
      s.h = 3.5 * *s.D + 5.0 * *s.O;
      return s;
    });
  }

 private:
  HeuristicConfig c_;
};

class NearestFrontierSelector final : public FrontierSelector {
 public:
  std::string name() const override { return "nf"; }
  Selection select(const std::vector<Frontier>& frontiers, const SelectionContext& ctx) const override {
    return select_with(frontiers, ctx, [&](const Frontier& f) {
      FrontierScore s;
      s.h = path_distance_of(f, ctx);
      return s;
    });
  }
};

class CfeSelector final : public FrontierSelector {
 public:
  explicit CfeSelector(const HeuristicConfig& c) : c_(c) {}
  std::string name() const override { return "cfe"; }
  Selection select(const std::vector<Frontier>& frontiers, const SelectionContext& ctx) const override {
    const GridGeometry& g = ctx.costmap.geometry;
    const double range = c_.cfe_sensor_range_m;
    const int n = static_cast<int>(std::ceil(range / g.resolution));
    return select_with(frontiers, ctx, [&](const Frontier& f) {
      FrontierScore s;
      const double path = path_distance_of(f, ctx);
      if (!f.goal_cell || !std::isfinite(path)) {
        s.h = kInf;
        return s;
      }
      const Cell c0 = *f.goal_cell;
      std::size_t unknown = 0;
      for (int y = std::max(0, c0.y - n); y <= std::min(g.height - 1, c0.y + n); ++y)
        for (int x = std::max(0, c0.x - n); x <= std::min(g.width - 1, c0.x + n); ++x) {
          const int dx = x - c0.x, dy = y - c0.y;
          if ((dx * dx + dy * dy) * g.resolution * g.resolution > range * range) continue;
          if (ctx.costmap.at({x, y}) == Costmap::kNoInformation) ++unknown;
        }
      const double gain = static_cast<double>(unknown) * g.resolution * g.resolution;
      s.h = -gain * std::exp(-c_.cfe_lambda * path);
      return s;
    });
  }

 private:
  HeuristicConfig c_;
};

class GdaeSelector final : public FrontierSelector {
 public:
  explicit GdaeSelector(const HeuristicConfig& c) : c_(c) {}
  std::string name() const override { return "gdae"; }
  Selection select(const std::vector<Frontier>& frontiers, const SelectionContext& ctx) const override {
    const GridGeometry& g = ctx.costmap.geometry;
    const int k = c_.gdae_kernel_cells;
    const double l1 = c_.gdae_l1_m, l2 = c_.gdae_l2_m;
    return select_with(frontiers, ctx, [&](const Frontier& f) {
      FrontierScore s;
      const double d = (f.centroid - ctx.robot.position()).norm();
      // e^a / e^b as e^(a − b): the same value, and it overflows only far beyond any map.
      const double distance_term = std::tanh(std::exp((d / l1) * (d / l1) - (l2 / l1) * (l2 / l1))) * l2;
      const Cell c0 = g.cell_of(f.centroid);
      double sum = 0.0;
      int count = 0;
      for (int y = c0.y - k / 2; y < c0.y - k / 2 + k; ++y)
        for (int x = c0.x - k / 2; x < c0.x - k / 2 + k; ++x) {
          if (!g.contains(Cell{x, y})) continue;
          const std::uint8_t v = ctx.costmap.at({x, y});
          sum += v == Costmap::kNoInformation ? 0.0 : (v >= Costmap::kInscribed ? 5.0 : 1.0);
          ++count;
        }
      const double kernel_term = std::min(50.0, std::exp(count > 0 ? sum / count : 0.0));
      s.h = distance_term + kernel_term;
      return s;
    });
  }

 private:
  HeuristicConfig c_;
};

}  // namespace

FrontierSelector::~FrontierSelector() = default;

std::vector<std::string> selector_names() {
  return {"fh", "fh-as-coded", "nf", "cfe", "gdae", "explore-lite", "fh-path", "gain", "tour"};
}

std::unique_ptr<FrontierSelector> make_selector(const std::string& name, const HeuristicConfig& config) {
  config.validate();
  if (name == "fh") return std::make_unique<FhSelector>(config);
  if (name == "fh-as-coded") return std::make_unique<FhAsCodedSelector>(config);
  if (name == "nf") return std::make_unique<NearestFrontierSelector>();
  if (name == "cfe") return std::make_unique<CfeSelector>(config);
  if (name == "gdae") return std::make_unique<GdaeSelector>(config);
  if (name == "explore-lite") return std::make_unique<ExploreLiteSelector>(config);
  if (name == "fh-path") return std::make_unique<FhPathSelector>(config);
  if (name == "gain") return make_gain_selector(config);
  if (name == "tour") return make_tour_selector(config);
  throw ParameterError("selector", "unknown name '" + name + "', expected one of: " + join(selector_names(), ", "));
}

}  // namespace fhdrl
