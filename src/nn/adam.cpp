#include <fhdrl/core/error.hpp>
#include <fhdrl/nn/adam.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace fhdrl {
namespace {

// Elements per pass: the four arrays' chunks (16 KiB each) stay in L1 between the three
// expressions, so the update streams each array from memory once instead of up to three times.
constexpr Eigen::Index kChunk = 4096;

// The same three expressions as the textbook form, on one chunk at a time: every element sees the
// same operations in the same order, so the result does not depend on the chunking.
void adam_update(float* param, const float* grad, float* m, float* v, Eigen::Index size, float beta1, float beta2,
                 float step_size, float eps_hat) {
  using Array = Eigen::Map<Eigen::ArrayXf>;
  using ConstArray = Eigen::Map<const Eigen::ArrayXf>;
  for (Eigen::Index begin = 0; begin < size; begin += kChunk) {
    const Eigen::Index n = std::min(kChunk, size - begin);
    const ConstArray g(grad + begin, n);
    Array mc(m + begin, n), vc(v + begin, n), p(param + begin, n);
    mc = beta1 * mc + (1.0f - beta1) * g;
    vc = beta2 * vc + (1.0f - beta2) * g.square();
    p -= step_size * mc / (vc.sqrt() + eps_hat);
  }
}

template <typename Param, typename Moment>
void adam_update(Param& param, const Param& grad, Moment& m, Moment& v, float beta1, float beta2, float step_size,
                 float eps_hat) {
  assert(grad.size() == param.size() && m.size() == param.size() && v.size() == param.size());
  adam_update(param.data(), grad.data(), m.data(), v.data(), param.size(), beta1, beta2, step_size, eps_hat);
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
