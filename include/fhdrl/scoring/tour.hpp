#pragma once
/// Open tours: from a start node through every other node once, ending anywhere — the order in
/// which a robot should visit its viewpoints.
#include <vector>

namespace fhdrl {

/// cost[i][j] >= 0: the cost of going from node i to node j. Node 0 is the start; no tour returns
/// to it, and its row may be anything; the costs between the other nodes are taken as symmetric by
/// the local search (the exact solve does not need it).
using TourCosts = std::vector<std::vector<double>>;

struct OpenTour {
  std::vector<int> order;  ///< the nodes after the start, in visiting order (node 0 not included)
  double cost = 0.0;       ///< sum of cost along 0 -> order[0] -> order[1] -> ...
  bool exact = false;      ///< solved by Held–Karp (optimal), else by local search
};

/// The cost of visiting `order` from node 0.
double open_tour_cost(const TourCosts& cost, const std::vector<int>& order);

/// The cheapest open tour: exact by Held–Karp dynamic programming (O(2^n · n²) time, O(2^n · n)
/// memory) when the n = cost.size() − 1 nodes to visit are at most exact_max; beyond that, the
/// better of a nearest-neighbour construction and `warm_start` (a previous order of the same
/// nodes, when it has them all), improved by 2-opt (segment reversal) and Or-opt (moving runs of
/// 1–3 nodes, either way round) until no move gains; each move is costed in O(1), a pass in O(n²). With an exact solution, `warm_start` is kept when it is as cheap
/// within `keep_tolerance` (a fraction), so the order does not flip between equal tours.
OpenTour solve_open_tour(const TourCosts& cost, int exact_max = 12, const std::vector<int>& warm_start = {},
                         double keep_tolerance = 1e-9);

}  // namespace fhdrl
