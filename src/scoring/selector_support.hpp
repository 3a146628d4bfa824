#pragma once
// Library-private: what every selector shares — the path distance of a frontier's goal, and the
// argmin over reachable frontiers — and the factories of the selectors in their own files.
#include <fhdrl/scoring/frontier_selector.hpp>

#include <cmath>
#include <limits>
#include <memory>

namespace fhdrl::selector_support {

constexpr double kInf = std::numeric_limits<double>::infinity();

inline double path_distance_of(const Frontier& f, const SelectionContext& ctx) {
  if (!f.goal_cell) return kInf;
  if (ctx.path_distances != nullptr) return ctx.path_distances->at(*f.goal_cell);
  return f.path_distance_m;
}

// Shared shape of every selector: score each frontier, then argmin h over the reachable ones.
template <typename ScoreFn>
Selection select_with(const std::vector<Frontier>& frontiers, const SelectionContext& ctx, ScoreFn score) {
  Selection s;
  s.scores.reserve(frontiers.size());
  for (const Frontier& f : frontiers) {
    FrontierScore fs = score(f);
    fs.reachable = f.goal.has_value() && std::isfinite(path_distance_of(f, ctx));
    s.scores.push_back(fs);
  }
  for (std::size_t i = 0; i < s.scores.size(); ++i) {
    // +inf marks a frontier the selector rules out (explore-lite's minimum size, tour's cap).
    if (!s.scores[i].reachable || std::isnan(s.scores[i].h) || s.scores[i].h == kInf) continue;
    if (!s.chosen || s.scores[i].h < s.scores[*s.chosen].h) s.chosen = i;
  }
  return s;
}

}  // namespace fhdrl::selector_support

namespace fhdrl {

/// "gain": argmin −gain · e^(−λ · path distance) (gain_selector.cpp).
std::unique_ptr<FrontierSelector> make_gain_selector(const HeuristicConfig& config);
/// "tour": the first viewpoint of the open tour through all worth-a-visit viewpoints (tour_selector.cpp).
std::unique_ptr<FrontierSelector> make_tour_selector(const HeuristicConfig& config);

}  // namespace fhdrl
