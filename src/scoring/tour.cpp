#include <fhdrl/scoring/tour.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>

namespace fhdrl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Held–Karp over subsets of nodes 1..n: best[S][j] = cheapest path from 0 through S ending at j.
OpenTour held_karp(const TourCosts& cost) {
  const int n = static_cast<int>(cost.size()) - 1;
  const std::size_t subsets = std::size_t{1} << n;
  std::vector<double> best(subsets * n, kInf);
  std::vector<std::int8_t> parent(subsets * n, -1);
  for (int j = 0; j < n; ++j) best[(std::size_t{1} << j) * n + j] = cost[0][j + 1];
  for (std::size_t s = 1; s < subsets; ++s) {
    for (int j = 0; j < n; ++j) {
      if (!(s >> j & 1)) continue;
      const double here = best[s * n + j];
      if (here == kInf) continue;
      for (int k = 0; k < n; ++k) {
        if (s >> k & 1) continue;
        const std::size_t t = s | (std::size_t{1} << k);
        const double via = here + cost[j + 1][k + 1];
        if (via < best[t * n + k]) {
          best[t * n + k] = via;
          parent[t * n + k] = static_cast<std::int8_t>(j);
        }
      }
    }
  }
  OpenTour tour;
  tour.exact = true;
  const std::size_t all = subsets - 1;
  int last = 0;
  for (int j = 1; j < n; ++j)
    if (best[all * n + j] < best[all * n + last]) last = j;
  tour.cost = best[all * n + last];
  for (std::size_t s = all; last >= 0;) {
    tour.order.push_back(last + 1);
    const int prev = parent[s * n + last];
    s &= ~(std::size_t{1} << last);
    last = prev;
  }
  std::reverse(tour.order.begin(), tour.order.end());
  return tour;
}

std::vector<int> nearest_neighbour(const TourCosts& cost) {
  const int n = static_cast<int>(cost.size());
  std::vector<bool> used(n, false);
  std::vector<int> order;
  int at = 0;
  used[0] = true;
  for (int step = 1; step < n; ++step) {
    int next = -1;
    for (int j = 1; j < n; ++j)
      if (!used[j] && (next < 0 || cost[at][j] < cost[at][next])) next = j;
    used[next] = true;
    order.push_back(next);
    at = next;
  }
  return order;
}

// The moves are costed by the edges they change, in O(1) each: costs between nodes >= 1 are taken
// as symmetric (path distances are), so a reversed run costs what it did; the start's row may be
// anything, since no move ever traverses an edge into node 0.
struct LocalSearch {
  const TourCosts& cost;
  std::vector<int>& order;

  int at(int i) const { return i < 0 ? 0 : order[i]; }
  double edge(int from, int to) const { return to < 0 ? 0.0 : cost[from][to]; }

  // Reverse order[i..k]: the edges into order[i] and out of order[k] change.
  bool two_opt() {
    const int n = static_cast<int>(order.size());
    for (int i = 0; i < n; ++i)
      for (int k = i + 1; k < n; ++k) {
        const int p = at(i - 1), next = k + 1 < n ? order[k + 1] : -1;
        const double delta = edge(p, order[k]) + edge(order[i], next) - edge(p, order[i]) - edge(order[k], next);
        if (delta < -1e-9) {
          std::reverse(order.begin() + i, order.begin() + k + 1);
          return true;
        }
      }
    return false;
  }

  // Move the run order[i..i+len-1], either way round, to another place.
  bool or_opt(int len) {
    const int n = static_cast<int>(order.size());
    for (int i = 0; i + len <= n; ++i) {
      const int first = order[i], last = order[i + len - 1];
      const int p = at(i - 1), next = i + len < n ? order[i + len] : -1;
      const double removed = edge(p, first) + edge(last, next) - edge(p, next);
      const int rest = n - len;
      auto rest_at = [&](int j) { return j < 0 ? 0 : (j < i ? order[j] : order[j + len]); };
      for (int j = 0; j <= rest; ++j) {
        if (j == i) continue;  // where it came from
        const int a = rest_at(j - 1), b = j < rest ? rest_at(j) : -1;
        for (const bool reversed : {false, true}) {
          const int head = reversed ? last : first, tail = reversed ? first : last;
          const double added = edge(a, head) + edge(tail, b) - edge(a, b);
          if (added - removed < -1e-9) {
            std::vector<int> run(order.begin() + i, order.begin() + i + len);
            if (reversed) std::reverse(run.begin(), run.end());
            order.erase(order.begin() + i, order.begin() + i + len);
            order.insert(order.begin() + j, run.begin(), run.end());
            return true;
          }
        }
      }
    }
    return false;
  }

  void run() {
    while (two_opt() || or_opt(1) || or_opt(2) || or_opt(3)) {
    }
  }
};

bool is_permutation_of_nodes(const std::vector<int>& order, int nodes) {
  if (static_cast<int>(order.size()) != nodes - 1) return false;
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < nodes - 1; ++i)
    if (sorted[i] != i + 1) return false;
  return true;
}

}  // namespace

double open_tour_cost(const TourCosts& cost, const std::vector<int>& order) {
  double total = 0.0;
  int at = 0;
  for (const int next : order) {
    total += cost[at][next];
    at = next;
  }
  return total;
}

OpenTour solve_open_tour(const TourCosts& cost, int exact_max, const std::vector<int>& warm_start,
                         double keep_tolerance) {
  const int nodes = static_cast<int>(cost.size());
  OpenTour tour;
  if (nodes <= 1) {
    tour.exact = true;
    return tour;
  }
  const bool warm = is_permutation_of_nodes(warm_start, nodes);
  if (nodes - 1 <= std::min(exact_max, 16)) {
    tour = held_karp(cost);
    if (warm && open_tour_cost(cost, warm_start) <= tour.cost * (1.0 + keep_tolerance) + 1e-12) {
      tour.order = warm_start;
      tour.cost = open_tour_cost(cost, warm_start);
    }
    return tour;
  }
  tour.order = nearest_neighbour(cost);
  tour.cost = open_tour_cost(cost, tour.order);
  if (warm && open_tour_cost(cost, warm_start) <= tour.cost) {
    tour.order = warm_start;
    tour.cost = open_tour_cost(cost, warm_start);
  }
  LocalSearch{cost, tour.order}.run();
  tour.cost = open_tour_cost(cost, tour.order);
  return tour;
}

}  // namespace fhdrl
