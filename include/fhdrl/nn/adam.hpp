#pragma once
/// Adam (Kingma & Ba 2015) with bias correction, over all parameters of one Mlp.
#include <fhdrl/nn/mlp.hpp>

#include <cstdint>
#include <vector>

namespace fhdrl {

struct AdamConfig {
  float learning_rate = 1e-3f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float epsilon = 1e-8f;

  /// Throws ParameterError naming the field unless lr > 0, betas in [0, 1), epsilon > 0.
  void validate() const;
};

class Adam {
 public:
  /// First and second moments shaped like net's layers, zero-initialised.
  Adam(const Mlp& net, const AdamConfig& config);

  /// One update of every weight and bias of net from its grad_weight / grad_bias (unitless).
  /// net must have the shape given at construction. Does not allocate.
  void step(Mlp& net);

  const AdamConfig& config() const { return config_; }
  /// Number of steps taken (t in the bias correction).
  std::int64_t step_count() const { return step_count_; }
  void set_step_count(std::int64_t t) { step_count_ = t; }

  /// Moments, per layer, same shapes as the weights / biases (exposed for checkpoints).
  std::vector<Mlp::Matrix>& weight_m() { return weight_m_; }
  std::vector<Mlp::Matrix>& weight_v() { return weight_v_; }
  std::vector<Mlp::Vector>& bias_m() { return bias_m_; }
  std::vector<Mlp::Vector>& bias_v() { return bias_v_; }
  const std::vector<Mlp::Matrix>& weight_m() const { return weight_m_; }
  const std::vector<Mlp::Matrix>& weight_v() const { return weight_v_; }
  const std::vector<Mlp::Vector>& bias_m() const { return bias_m_; }
  const std::vector<Mlp::Vector>& bias_v() const { return bias_v_; }

 private:
  AdamConfig config_;
  std::int64_t step_count_ = 0;
  std::vector<Mlp::Matrix> weight_m_, weight_v_;
  std::vector<Mlp::Vector> bias_m_, bias_v_;
};

}  // namespace fhdrl
