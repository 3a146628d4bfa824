#include <fhdrl/control/regulated_pure_pursuit.hpp>
#include <fhdrl/control/td3_controller.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/exploration/controller_factory.hpp>

#include <cstdlib>
#include <filesystem>

namespace fhdrl {

std::vector<std::string> controller_names() { return {"classical", "td3"}; }

std::string default_weights_path(const std::string& data_dir) {
  return (std::filesystem::path(data_dir) / ".." / "weights" / kShippedTd3Weights).lexically_normal().string();
}

namespace {

std::string resolve_td3_weights(const std::string& weights) {
  if (!weights.empty()) return weights;
  std::vector<std::string> candidates;
  // The environment variable is how tests and an installed tree point at data/ without
  // compiling its path into the library.
  if (const char* data_dir = std::getenv("FHDRL_DATA_DIR"); data_dir && *data_dir)
    candidates.push_back(default_weights_path(data_dir));
  candidates.push_back(std::string("weights/") + kShippedTd3Weights);
  std::string tried;
  for (const auto& c : candidates) {
    if (std::filesystem::exists(c)) return c;
    tried += (tried.empty() ? "" : ", ") + c;
  }
  throw FileError(candidates.back(), "no TD3 weights given and no shipped actor found (tried " + tried +
                                         "); pass --weights or set FHDRL_DATA_DIR");
}

}  // namespace

std::unique_ptr<Controller> make_controller(const std::string& name, const ExplorationConfig& config,
                                            const std::string& weights) {
  if (name == "classical") {
    if (!weights.empty()) throw ParameterError("--weights", "only applies to --controller td3");
    return std::make_unique<RegulatedPurePursuit>(config.controller);
  }
  if (name == "td3") {
    Td3ControllerConfig td3 = config.td3;
    td3.goal_tolerance = config.controller.goal_tolerance;
    return Td3Controller::from_file(resolve_td3_weights(weights), td3);
  }
  std::string names;
  for (const auto& n : controller_names()) names += (names.empty() ? "" : ", ") + n;
  throw ParameterError("controller", "unknown controller '" + name + "'; valid: " + names);
}

}  // namespace fhdrl
