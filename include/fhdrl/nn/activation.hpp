#pragma once
/// Element-wise activation functions of a dense layer.
#include <string>

namespace fhdrl {

enum class ActivationKind { Identity, Relu, LeakyRelu, Tanh };

/// An activation; slope is used by LeakyRelu only (output = slope * x for x < 0).
struct Activation {
  ActivationKind kind = ActivationKind::Identity;
  float slope = 0.01f;

  /// Named constructors; leaky_relu slope is dOutput/dInput for negative inputs.
  static Activation identity() { return {ActivationKind::Identity, 0.0f}; }
  static Activation relu() { return {ActivationKind::Relu, 0.0f}; }
  static Activation leaky_relu(float slope = 0.01f) { return {ActivationKind::LeakyRelu, slope}; }
  static Activation tanh() { return {ActivationKind::Tanh, 0.0f}; }

  /// Same kind (and same slope for LeakyRelu).
  bool operator==(const Activation& o) const {
    return kind == o.kind && (kind != ActivationKind::LeakyRelu || slope == o.slope);
  }
  bool operator!=(const Activation& o) const { return !(*this == o); }
};

/// Name as stored in weights metadata: "identity", "relu", "tanh", "leaky_relu:<slope>".
std::string activation_name(const Activation& activation);

/// Inverse of activation_name; throws ParameterError(field, ...) for an unknown name.
Activation parse_activation(const std::string& name, const std::string& field);

}  // namespace fhdrl
