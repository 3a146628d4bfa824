#include <fhdrl/control/controller.hpp>

namespace fhdrl {

// Out of line so the vtable has one home.
Controller::~Controller() = default;

}  // namespace fhdrl
