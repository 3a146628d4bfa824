#include <fhdrl/control/regulated_pure_pursuit.hpp>
#include <fhdrl/control/td3_controller.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>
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

const char* to_string(ControllerKind kind) { return kind == ControllerKind::Td3 ? "td3" : "classical"; }

ControllerKind parse_controller_kind(const std::string& name, const std::string& field) {
  if (name == "classical") return ControllerKind::Classical;
  if (name == "td3") return ControllerKind::Td3;
  throw ParameterError(field, "unknown controller '" + name + "'; valid: " + join(controller_names(), ", "));
}

std::unique_ptr<Controller> make_controller(ControllerKind kind, const ExplorationConfig& config,
                                            const std::string& weights) {
  if (kind == ControllerKind::Classical) {
    if (!weights.empty()) throw ParameterError("--weights", "only applies to --controller td3");
    return std::make_unique<RegulatedPurePursuit>(config.controller);
  }
  Td3ControllerConfig td3 = config.td3;
  td3.goal_tolerance = config.controller.goal_tolerance;
  std::unique_ptr<Td3Controller> controller = Td3Controller::from_file(resolve_td3_weights(weights), td3);
  controller->set_fallback(std::make_unique<RegulatedPurePursuit>(config.controller));
  return controller;
}

std::unique_ptr<Controller> make_controller(const std::string& name, const ExplorationConfig& config,
                                            const std::string& weights) {
  return make_controller(parse_controller_kind(name), config, weights);
}

}  // namespace fhdrl
