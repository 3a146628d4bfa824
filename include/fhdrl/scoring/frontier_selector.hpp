#pragma once
/// Frontier selection: score every frontier and choose the one with the lowest h.
///
/// Names accepted by make_selector():
///  - "fh": the paper. h = γ·D(d) + (1 − γ)·O, d = Euclidean robot -> centroid (metres).
///  - "fh-as-coded": the authors' ROS 2 code. h = 3.5·D(d) + 5.0·O'·sech(cells / 1.6), d = Euclidean
///    robot -> nearest frontier cell; O' from occupancy_term_as_coded(). D and O report D(d) and
///    O'·sech(cells/1.6).
///  - "nf": nearest frontier by path. h = path distance to the goal cell (metres); D, O empty.
///  - "cfe": no public formula exists, so this is an assumption: utility = information gain ·
///    e^(−λ·path distance), with information gain = unknown area (m²) of the costmap within
///    cfe_sensor_range_m of the goal point, λ = cfe_lambda; h = −utility. D, O empty.
///  - "gdae": GDAE's IDLE heuristic without its global-goal term, d = Euclidean robot -> centroid:
///    h = tanh( e^((d/l1)²) / e^((l2/l1)²) )·l2 + min(50, e^(Σ_kernel m / count)), with the square
///    kernel of gdae_kernel_cells at the centroid (cells on the grid only), m = 0 unknown (255),
///    5 obstacle (253, 254), 1 otherwise. D, O empty.
///  - "explore-lite": the ROS explore_lite package's cost, potential_scale · distance · resolution −
///    gain_scale · cells · resolution, distance = straight line robot cell -> nearest frontier cell
///    (metres), with its params.yaml values 3.0 / 1.0 and min_frontier_size 0.75 m (smaller: h = +inf).
///  - "fh-path": the paper's h with d = path distance to the goal point.
///  - "gain": h = −gain · e^(−gain_lambda · path distance), gain = the unknown area (m²) the lidar
///    would see from the goal point (InformationGain: ray cast, occluded by lethal cells).
///  - "tour": an open tour from the robot through the goal points worth a visit (gain >=
///    tour_min_gain_m2; all when none is), costed by path distance plus a turn cost from the robot's
///    heading, solved exactly up to tour_exact_max and by 2-opt/Or-opt beyond; h = the cost of the
///    best tour that starts at that frontier, so the tour's first viewpoint has the lowest h.
/// chosen = argmin h over reachable frontiers (a goal and a finite path distance) whose h is not
/// +inf; ties go to the lower index. Unreachable frontiers are still scored (h may be +inf).
/// "gain" and "tour" keep caches between calls (gains per viewpoint, distances between
/// viewpoints, the last tour): one selector instance per exploration run, not shared by threads.
#include <fhdrl/core/costmap.hpp>
#include <fhdrl/core/types.hpp>
#include <fhdrl/frontier/frontier.hpp>
#include <fhdrl/frontier/path_distance.hpp>
#include <fhdrl/scoring/heuristic_config.hpp>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fhdrl {

struct FrontierScore {
  std::optional<double> D;  ///< distance score, when the selector has one
  std::optional<double> O;  ///< occupancy score, when the selector has one
  double h = 0.0;           ///< the value minimised (units depend on the selector)
  bool reachable = false;   ///< a goal exists and the path distance to it is finite
  std::optional<double> gain_m2;  ///< gain, tour: unknown area the lidar would see from the goal point, m²
  std::optional<int> tour_rank;   ///< tour: 0 for the first viewpoint of the tour, 1 for the next, ...
};

struct Selection {
  std::vector<FrontierScore> scores;  ///< one per frontier, same order
  std::optional<std::size_t> chosen;  ///< index of the chosen frontier; empty when none is reachable
};

struct SelectionContext {
  const Costmap& costmap;                  ///< the robot's costmap (Nav2 values), map frame
  Pose2 robot;                             ///< robot pose, map frame, metres / radians
  const PathDistanceField* path_distances; ///< distances from the robot; null: use Frontier::path_distance_m
};

class FrontierSelector {
 public:
  virtual ~FrontierSelector();
  /// The registered name ("fh", ...).
  virtual std::string name() const = 0;
  /// Scores every frontier (map frame) and chooses argmin h over the reachable ones.
  virtual Selection select(const std::vector<Frontier>& frontiers, const SelectionContext& context) const = 0;
};

/// A selector by name (see the list above); throws ParameterError listing the valid names, or for a
/// config that fails validate().
std::unique_ptr<FrontierSelector> make_selector(const std::string& name, const HeuristicConfig& config = {});

/// The names make_selector() accepts, in a fixed order.
std::vector<std::string> selector_names();

}  // namespace fhdrl
