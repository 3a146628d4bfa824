#include <fhdrl/control/regulated_pure_pursuit.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/controller_factory.hpp>

namespace fhdrl {

std::vector<std::string> controller_names() { return {"classical"}; }

std::unique_ptr<Controller> make_controller(const std::string& name, const ExplorationConfig& config,
                                            const std::string& weights) {
  if (name == "classical") {
    if (!weights.empty()) throw ParameterError("--weights", "only applies to --controller td3");
    return std::make_unique<RegulatedPurePursuit>(config.controller);
  }
  std::string names;
  for (const auto& n : controller_names()) names += (names.empty() ? "" : ", ") + n;
  throw ParameterError("controller", "unknown controller '" + name + "'; valid: " + names);
}

}  // namespace fhdrl
