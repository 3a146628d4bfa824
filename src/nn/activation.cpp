#include <fhdrl/core/error.hpp>
#include <fhdrl/nn/activation.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace fhdrl {

std::string activation_name(const Activation& activation) {
  switch (activation.kind) {
    case ActivationKind::Identity: return "identity";
    case ActivationKind::Relu: return "relu";
    case ActivationKind::Tanh: return "tanh";
    case ActivationKind::LeakyRelu: {
      std::ostringstream os;
      os.precision(9);  // enough digits that a float slope survives the round trip exactly
      os << "leaky_relu:" << activation.slope;
      return os.str();
    }
  }
  return "identity";
}

Activation parse_activation(const std::string& name, const std::string& field) {
  if (name == "identity" || name == "linear") return Activation::identity();
  if (name == "relu") return Activation::relu();
  if (name == "tanh") return Activation::tanh();
  const std::string prefix = "leaky_relu";
  if (name == prefix) return Activation::leaky_relu();
  if (name.compare(0, prefix.size() + 1, prefix + ":") == 0) {
    const std::string number = name.substr(prefix.size() + 1);
    char* end = nullptr;
    const float slope = std::strtof(number.c_str(), &end);
    if (!number.empty() && end == number.c_str() + number.size() && std::isfinite(slope))
      return Activation::leaky_relu(slope);
  }
  throw ParameterError(field, "unknown activation '" + name +
                                  "' (expected identity, relu, tanh or leaky_relu:<slope>)");
}

}  // namespace fhdrl
