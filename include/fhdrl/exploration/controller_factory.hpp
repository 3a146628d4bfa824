#pragma once
/// Local controllers by name, as fhdrl_explore and fhdrl_bench offer them.
#include <fhdrl/control/controller.hpp>
#include <fhdrl/exploration/exploration_config.hpp>

#include <memory>
#include <string>
#include <vector>

namespace fhdrl {

/// File name of the shipped TD3 actor inside the project's weights/ folder.
inline constexpr const char* kShippedTd3Weights = "td3_actor.safetensors";

/// The shipped actor for a data folder: `data_dir`/../weights/td3_actor.safetensors (the project's
/// layout: data/ and weights/ side by side). Apps pass their FHDRL_DATA_DIR; no file check here.
std::string default_weights_path(const std::string& data_dir);

/// The local controllers an exploration trial can drive with.
enum class ControllerKind {
  Classical,  ///< A* path + Regulated Pure Pursuit
  Td3,        ///< the TD3 policy behind its shield and safety filter
};

/// "classical" or "td3".
const char* to_string(ControllerKind kind);
/// The kind named `name`; ParameterError naming `field` and the valid names otherwise.
ControllerKind parse_controller_kind(const std::string& name, const std::string& field = "controller");

/// Classical: RegulatedPurePursuit with config.controller; Td3: the TD3 policy controller with the
/// actor in `weights`, falling back as the string overload says.
std::unique_ptr<Controller> make_controller(ControllerKind kind, const ExplorationConfig& config,
                                            const std::string& weights = {});

/// "classical" (RegulatedPurePursuit with config.controller) or "td3" (the TD3 policy controller
/// with the actor in `weights`). An empty `weights` for "td3" falls back to the first existing
/// of default_weights_path($FHDRL_DATA_DIR) and ./weights/td3_actor.safetensors (FileError listing
/// both when neither exists). Throws ParameterError for another name, FileError/FormatError for bad weights.
std::unique_ptr<Controller> make_controller(const std::string& name, const ExplorationConfig& config,
                                            const std::string& weights = {});

/// The names make_controller() accepts.
std::vector<std::string> controller_names();

}  // namespace fhdrl
