#pragma once
/// Cost-aware 8-connected A* on a Nav2-valued costmap (the global planner of the exploration loop).
#include <fhdrl/core/costmap.hpp>
#include <fhdrl/core/grid_geometry.hpp>
#include <fhdrl/core/types.hpp>
#include <fhdrl/planning/inflation.hpp>

#include <cstdint>
#include <vector>

namespace fhdrl {

struct PlannerConfig {
  /// Step cost = length * (1 + cost_weight * cell_cost / 252); 0 gives the shortest geometric path.
  double cost_weight = 3.0;
  /// Nav2's allow_unknown: plan through unknown (255) cells, charging them unknown_cost.
  bool allow_unknown = false;
  /// Cost (0..252) charged for an unknown cell when allow_unknown holds. NavFn charges unknown
  /// space just below obstacles, so known free space is preferred; lower it to plan more optimistically.
  double unknown_cost = 252.0;
  /// Metres from the nearest lethal cell centre within which the robot cannot turn in place: the
  /// waffle_pi box's corner radius (0.208 m) plus the controllers' contact margin (0.02 m) plus
  /// about half a cell. The band between the inscribed radius and this is passable but tight: a
  /// robot on a path through it can drive along the path but may not be able to turn onto the next
  /// leg (the inner corner of a bend in a narrow corridor). Values at or below the inflation's
  /// inscribed radius make the band empty.
  double turn_clearance_m = 0.26;
  /// Extra step cost in the tight band, in units of the step's length: entering such a cell costs
  /// length * (1 + cost_weight * cost / 252 + turn_band_weight). Paths then keep out of the band
  /// wherever the space allows (the middle of a narrow corridor, the outside of a bend) and still
  /// pass through it where they must (a narrow door, a goal next to a wall). 0: off.
  double turn_band_weight = 3.0;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

struct PlanResult {
  enum class Status { Ok, StartBlocked, GoalBlocked, NoPath };
  Status status = Status::NoPath;
  std::vector<Cell> cells;  ///< start..goal inclusive, 8-connected; empty unless Ok
  Path path;                ///< map-frame metres: cell centres (the world overload puts the exact start/goal at the ends)
  double cost = 0.0;        ///< sum of step costs, metres weighted by (1 + w*c/252)
  double length_m = 0.0;    ///< geometric length of `path`, metres

  bool ok() const { return status == Status::Ok; }
};

/// A* with buffers kept between calls: stamps instead of clearing, one binary heap reused.
///
/// Passability: a cell is passable when its cost is below 253 (and, with allow_unknown, when it is 255).
/// Start rule: the robot may stand in an inscribed (253) or unknown cell, e.g. close to a wall or before
/// the map covers it. From such an impassable cell the search may step into inscribed (253) cells or
/// passable ones, never lethal (254) or (without allow_unknown) unknown ones, so a path can lead out of
/// the inscribed band but never back into it. A start in a lethal cell or off the grid is StartBlocked.
/// A goal that is off the grid or impassable is GoalBlocked. Diagonal moves need both orthogonal
/// neighbours enterable (no corner cutting).
///
/// Tight band: a cell whose cost is at least the inflation's cost at PlannerConfig::turn_clearance_m
/// (Nav2's costs fall with the distance, so these are the cells closer than that, give or take a
/// cost step) is charged turn_band_weight more per unit of length.
class AStarPlanner {
 public:
  /// `inflation` is the configuration the costmaps to be planned on were inflated with; it turns
  /// turn_clearance_m into a cost. Throws ParameterError if the config is invalid.
  explicit AStarPlanner(const PlannerConfig& config = {}, const InflationConfig& inflation = {});

  /// Plans between two cells of the costmap; fills `out`, reusing its vectors' capacity.
  void plan(const Costmap& costmap, Cell start, Cell goal, PlanResult& out);
  /// Plans between two map-frame points (metres); path.front()/back() are the exact points.
  void plan(const Costmap& costmap, const Vec2& start, const Vec2& goal, PlanResult& out);
  /// Convenience form returning a fresh result (allocates the result's vectors).
  PlanResult plan(const Costmap& costmap, Cell start, Cell goal);
  /// Convenience form for map-frame points, metres.
  PlanResult plan(const Costmap& costmap, const Vec2& start, const Vec2& goal);

  /// The validated configuration.
  const PlannerConfig& config() const { return config_; }
  /// Cells expanded by the last call (for benchmarks and tests of the heuristic).
  std::size_t expanded() const { return expanded_; }

 private:
  struct HeapEntry {
    double f;
    double g;
    std::int32_t index;
  };

  void prepare(std::size_t cells);
  /// The weighted A* search from start to goal (both on the grid, goal enterable); true when the
  /// goal was reached, with g_ and parent_ holding the result.
  bool search(const Costmap& costmap, Cell start, Cell goal);
  /// Cost (0..252) of entering a cell, or a negative value when the move is forbidden from `from_cost`.
  double enter_cost(std::uint8_t from_cost, std::uint8_t to_cost) const;
  /// The lowest cost of the tight band on a costmap of this resolution (> 252: no band).
  double tight_band_cost(double resolution);

  PlannerConfig config_;
  InflationConfig inflation_;
  double band_resolution_ = -1.0;
  double band_cost_ = 256.0;
  std::vector<std::uint32_t> seen_stamp_;
  std::vector<std::uint32_t> closed_stamp_;
  std::vector<double> g_;
  std::vector<std::int32_t> parent_;
  std::vector<HeapEntry> heap_;
  std::uint32_t stamp_ = 0;
  std::size_t expanded_ = 0;
};

}  // namespace fhdrl
