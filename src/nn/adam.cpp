#include <fhdrl/core/error.hpp>
#include <fhdrl/nn/adam.hpp>

#include <cassert>
#include <cmath>

namespace fhdrl {
namespace {

template <typename Param, typename Moment>
void adam_update(Param& param, const Param& grad, Moment& m, Moment& v, float beta1, float beta2, float step_size,
                 float eps_hat) {
  m = beta1 * m + (1.0f - beta1) * grad;
  v = beta2 * v + (1.0f - beta2) * grad.cwiseProduct(grad);
  param.array() -= step_size * m.array() / (v.array().sqrt() + eps_hat);
}

}  // namespace

void AdamConfig::validate() const {
  require(std::isfinite(learning_rate) && learning_rate > 0.0f, "adam.learning_rate", "> 0", learning_rate);
  require(beta1 >= 0.0f && beta1 < 1.0f, "adam.beta1", "in [0, 1)", beta1);
  require(beta2 >= 0.0f && beta2 < 1.0f, "adam.beta2", "in [0, 1)", beta2);
  require(std::isfinite(epsilon) && epsilon > 0.0f, "adam.epsilon", "> 0", epsilon);
}

Adam::Adam(const Mlp& net, const AdamConfig& config) : config_(config) {
  config_.validate();
  for (int l = 0; l < net.layer_count(); ++l) {
    const auto& layer = net.layer(l);
    weight_m_.push_back(Mlp::Matrix::Zero(layer.weight.rows(), layer.weight.cols()));
    weight_v_.push_back(Mlp::Matrix::Zero(layer.weight.rows(), layer.weight.cols()));
    bias_m_.push_back(Mlp::Vector::Zero(layer.bias.size()));
    bias_v_.push_back(Mlp::Vector::Zero(layer.bias.size()));
  }
}

void Adam::step(Mlp& net) {
  assert(net.layer_count() == static_cast<int>(weight_m_.size()));
  ++step_count_;
  // Bias correction folded into the step size and epsilon:
  //   lr * m_hat / (sqrt(v_hat) + eps) == (lr * sqrt(c2) / c1) * m / (sqrt(v) + eps * sqrt(c2)),
  // with c1 = 1 - beta1^t, c2 = 1 - beta2^t, which saves two passes over the moments.
  const double t = static_cast<double>(step_count_);
  const double c1 = 1.0 - std::pow(static_cast<double>(config_.beta1), t);
  const double c2 = 1.0 - std::pow(static_cast<double>(config_.beta2), t);
  const float step_size = static_cast<float>(config_.learning_rate * std::sqrt(c2) / c1);
  const float eps_hat = static_cast<float>(config_.epsilon * std::sqrt(c2));
  for (int l = 0; l < net.layer_count(); ++l) {
    auto& layer = net.layer(l);
    const auto i = static_cast<std::size_t>(l);
    adam_update(layer.weight, layer.grad_weight, weight_m_[i], weight_v_[i], config_.beta1, config_.beta2, step_size,
                eps_hat);
    adam_update(layer.bias, layer.grad_bias, bias_m_[i], bias_v_[i], config_.beta1, config_.beta2, step_size,
                eps_hat);
  }
}

}  // namespace fhdrl
