// "gain": information gain measured by what the lidar would see from each frontier's goal point
// (InformationGain's ray cast on the current costmap), discounted by the path to it:
// h = −gain · e^(−gain_lambda · path distance).
#include <fhdrl/scoring/information_gain.hpp>

#include "scoring/selector_support.hpp"

#include <cmath>

namespace fhdrl {
namespace {

using selector_support::path_distance_of;
using selector_support::select_with;

class GainSelector final : public FrontierSelector {
 public:
  explicit GainSelector(const HeuristicConfig& c) : c_(c), gain_(InformationGainConfig{c.gain_range_m, c.gain_rays}) {}
  std::string name() const override { return "gain"; }
  Selection select(const std::vector<Frontier>& frontiers, const SelectionContext& ctx) const override {
    gain_.refresh(ctx.costmap);
    return select_with(frontiers, ctx, [&](const Frontier& f) {
      FrontierScore s;
      const double path = path_distance_of(f, ctx);
      if (!f.goal_cell || !std::isfinite(path)) {
        s.h = selector_support::kInf;
        return s;
      }
      const double gain = gain_.cached(ctx.costmap, *f.goal_cell);
      s.gain_m2 = gain;
      s.h = -gain * std::exp(-c_.gain_lambda * path);
      return s;
    });
  }

 private:
  HeuristicConfig c_;
  mutable InformationGain gain_;  // a cache: select() stays logically const
};

}  // namespace

std::unique_ptr<FrontierSelector> make_gain_selector(const HeuristicConfig& config) {
  return std::make_unique<GainSelector>(config);
}

}  // namespace fhdrl
