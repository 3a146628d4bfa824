#pragma once
/// Local controllers by name, as fhdrl_explore and fhdrl_bench offer them.
#include <fhdrl/control/controller.hpp>
#include <fhdrl/exploration/exploration_config.hpp>

#include <memory>
#include <string>

namespace fhdrl {

/// "classical" (RegulatedPurePursuit with config.controller) or "td3" (the policy in `weights`, or
/// the shipped actor when empty). Throws ParameterError for another name, FileError/FormatError for bad weights.
std::unique_ptr<Controller> make_controller(const std::string& name, const ExplorationConfig& config,
                                            const std::string& weights = {});

/// The names make_controller() accepts.
std::vector<std::string> controller_names();

}  // namespace fhdrl
