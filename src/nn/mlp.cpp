#include <fhdrl/core/error.hpp>
#include <fhdrl/nn/mlp.hpp>

#include "nn/sgemm.hpp"

#include <cassert>
#include <cmath>
#include <string>

namespace fhdrl {
namespace {

// In-place activation of a pre-activation block (vector or matrix).
template <typename Derived>
void apply_activation(const Activation& act, Eigen::MatrixBase<Derived>& x) {
  using Scalar = typename Derived::Scalar;
  switch (act.kind) {
    case ActivationKind::Identity: break;
    case ActivationKind::Relu: x = x.cwiseMax(Scalar(0)); break;
    case ActivationKind::LeakyRelu: {
      const Scalar slope = static_cast<Scalar>(act.slope);
      x = (x.array() > Scalar(0)).select(x.array(), slope * x.array()).matrix();
      break;
    }
    case ActivationKind::Tanh: x = x.array().tanh().matrix(); break;
  }
}

// out <- act(out + bias) in place, out holding W x. Only LeakyRelu keeps the pre-activation (in
// pre): for the other kinds the derivative follows from the output (multiply_by_derivative).
template <typename Matrix, typename Vector>
void add_bias_and_activate(const Activation& act, const Vector& bias, Matrix& out, Matrix& pre) {
  using Scalar = typename Matrix::Scalar;
  switch (act.kind) {
    case ActivationKind::Identity: out.colwise() += bias; break;
    case ActivationKind::Relu: {
      // A plain loop: it vectorises, where Eigen 3.4's select() runs one coefficient at a time.
      const Eigen::Index rows = out.rows();
      for (Eigen::Index c = 0; c < out.cols(); ++c) {
        Scalar* column = out.data() + c * rows;
        for (Eigen::Index r = 0; r < rows; ++r) {
          const Scalar y = column[r] + bias[r];
          column[r] = y > Scalar(0) ? y : Scalar(0);
        }
      }
      break;
    }
    case ActivationKind::LeakyRelu: {
      const Scalar slope = static_cast<Scalar>(act.slope);
      pre = out.colwise() + bias;
      out = (pre.array() > Scalar(0)).select(pre.array(), slope * pre.array()).matrix();
      break;
    }
    case ActivationKind::Tanh:
      out.colwise() += bias;
      out = out.array().tanh().matrix();
      break;
  }
}

// delta <- delta * act'(pre), from post = act(pre): relu(x) > 0 exactly when x > 0, and tanh' is
// 1 - tanh^2. pre is read for LeakyRelu only (a negative slope breaks the sign argument).
template <typename Matrix>
void multiply_by_derivative(const Activation& act, const Matrix& pre, const Matrix& post, Matrix& delta) {
  using Scalar = typename Matrix::Scalar;
  switch (act.kind) {
    case ActivationKind::Identity: break;
    case ActivationKind::Relu: {
      const Scalar* y = post.data();
      Scalar* d = delta.data();
      for (Eigen::Index i = 0; i < delta.size(); ++i) d[i] = y[i] > Scalar(0) ? d[i] : Scalar(0);
      break;
    }
    case ActivationKind::LeakyRelu: {
      const Scalar slope = static_cast<Scalar>(act.slope);
      delta = (pre.array() > Scalar(0)).select(delta.array(), slope * delta.array()).matrix();
      break;
    }
    case ActivationKind::Tanh: delta.array() *= Scalar(1) - post.array().square(); break;
  }
}

// dst = op(a) * op(b), dst already shaped. Double (gradient checks) keeps Eigen's product.
template <typename Matrix>
void multiply(const Matrix& a, bool transpose_a, const Matrix& b, bool transpose_b, Matrix& dst) {
  if (!transpose_a && !transpose_b) {
    dst.noalias() = a * b;
  } else if (!transpose_a) {
    dst.noalias() = a * b.transpose();
  } else if (!transpose_b) {
    dst.noalias() = a.transpose() * b;
  } else {
    dst.noalias() = a.transpose() * b.transpose();
  }
}

detail::ConstBlock block(const Eigen::MatrixXf& m) {
  return {m.data(), static_cast<int>(m.rows()), static_cast<int>(m.cols()), static_cast<int>(m.rows())};
}

// Float, the training path: the widest GEMM kernel this CPU runs (nn/sgemm.hpp).
void multiply(const Eigen::MatrixXf& a, bool transpose_a, const Eigen::MatrixXf& b, bool transpose_b,
              Eigen::MatrixXf& dst) {
  const auto ld = static_cast<int>(dst.rows());
  detail::sgemm(block(a), transpose_a, block(b), transpose_b,
                {dst.data(), static_cast<int>(dst.rows()), static_cast<int>(dst.cols()), ld});
}

void validate_shape(const std::vector<int>& sizes, const std::vector<Activation>& activations) {
  require(sizes.size() >= 2, "mlp.layer_sizes.size", ">= 2 (inputs and outputs)", static_cast<double>(sizes.size()));
  for (std::size_t i = 0; i < sizes.size(); ++i)
    require(sizes[i] > 0, "mlp.layer_sizes[" + std::to_string(i) + "]", "> 0", sizes[i]);
  require(activations.size() == sizes.size() - 1, "mlp.activations.size", "layer_sizes.size() - 1 = " +
          std::to_string(sizes.size() - 1), static_cast<double>(activations.size()));
  for (std::size_t i = 0; i < activations.size(); ++i) {
    const float slope = activations[i].slope;
    if (activations[i].kind == ActivationKind::LeakyRelu)
      require(std::isfinite(slope), "mlp.activations[" + std::to_string(i) + "].slope", "finite", slope);
  }
}

}  // namespace

template <typename Scalar>
BasicMlp<Scalar>::BasicMlp(std::vector<int> layer_sizes, std::vector<Activation> activations)
    : sizes_(std::move(layer_sizes)) {
  validate_shape(sizes_, activations);
  layers_.resize(activations.size());
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    Layer& layer = layers_[l];
    layer.weight = Matrix::Zero(sizes_[l + 1], sizes_[l]);
    layer.bias = Vector::Zero(sizes_[l + 1]);
    layer.grad_weight = Matrix::Zero(sizes_[l + 1], sizes_[l]);
    layer.grad_bias = Vector::Zero(sizes_[l + 1]);
    layer.activation = activations[l];
  }
  allocate_buffers();
}

template <typename Scalar>
BasicMlp<Scalar>::BasicMlp(std::vector<int> layer_sizes, std::vector<Activation> activations, Rng& rng)
    : BasicMlp(std::move(layer_sizes), std::move(activations)) {
  for (auto& layer : layers_) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(layer.weight.cols()));
    // Column-major fill order is part of the seeded contract: change it and every seed changes.
    for (Eigen::Index i = 0; i < layer.weight.size(); ++i)
      layer.weight.data()[i] = static_cast<Scalar>(rng.uniform(-bound, bound));
    for (Eigen::Index i = 0; i < layer.bias.size(); ++i) layer.bias[i] = static_cast<Scalar>(rng.uniform(-bound, bound));
  }
}

template <typename Scalar>
void BasicMlp<Scalar>::allocate_buffers() {
  single_.resize(layers_.size());
  pre_.resize(layers_.size());
  post_.resize(layers_.size());
  delta_.resize(layers_.size());
  for (std::size_t l = 0; l < layers_.size(); ++l) single_[l] = Vector::Zero(sizes_[l + 1]);
}

template <typename Scalar>
std::vector<Activation> BasicMlp<Scalar>::activations() const {
  std::vector<Activation> out;
  for (const auto& layer : layers_) out.push_back(layer.activation);
  return out;
}

template <typename Scalar>
std::size_t BasicMlp<Scalar>::parameter_count() const {
  std::size_t n = 0;
  for (const auto& layer : layers_) n += static_cast<std::size_t>(layer.weight.size() + layer.bias.size());
  return n;
}

template <typename Scalar>
void BasicMlp<Scalar>::forward(const Scalar* input, Scalar* output) {
  const Eigen::Map<const Vector> x(input, sizes_.front());
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    Vector& y = single_[l];
    if (l == 0) {
      y.noalias() = layer.weight * x;
    } else {
      y.noalias() = layer.weight * single_[l - 1];
    }
    y += layer.bias;
    apply_activation(layer.activation, y);
  }
  Eigen::Map<Vector>(output, sizes_.back()) = single_.back();
}

template <typename Scalar>
const typename BasicMlp<Scalar>::Matrix& BasicMlp<Scalar>::forward(const Eigen::Ref<const Matrix>& input) {
  assert(input.rows() == sizes_.front());
  batch_input_ = input;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    const Matrix& x = l == 0 ? batch_input_ : post_[l - 1];
    post_[l].resize(layer.weight.rows(), x.cols());
    multiply(layer.weight, false, x, false, post_[l]);
    add_bias_and_activate(layer.activation, layer.bias, post_[l], pre_[l]);
  }
  return post_.back();
}

template <typename Scalar>
void BasicMlp<Scalar>::backward(const Eigen::Ref<const Matrix>& grad_output, Matrix* grad_input) {
  backpropagate(grad_output, grad_input, true);
}

template <typename Scalar>
void BasicMlp<Scalar>::backward_input_only(const Eigen::Ref<const Matrix>& grad_output, Matrix& grad_input) {
  backpropagate(grad_output, &grad_input, false);
}

template <typename Scalar>
void BasicMlp<Scalar>::backpropagate(const Eigen::Ref<const Matrix>& grad_output, Matrix* grad_input,
                                     bool parameter_gradients) {
  assert(!layers_.empty() && grad_output.rows() == sizes_.back() && grad_output.cols() == post_.back().cols());
  const std::size_t last = layers_.size() - 1;
  delta_[last] = grad_output;
  for (std::size_t l = last + 1; l-- > 0;) {
    Layer& layer = layers_[l];
    multiply_by_derivative(layer.activation, pre_[l], post_[l], delta_[l]);
    if (parameter_gradients) {
      const Matrix& x = l == 0 ? batch_input_ : post_[l - 1];
      multiply(delta_[l], false, x, true, layer.grad_weight);
      layer.grad_bias.noalias() = delta_[l].rowwise().sum();
    }
    Matrix* below = l > 0 ? &delta_[l - 1] : grad_input;
    if (below) {
      below->resize(layer.weight.cols(), delta_[l].cols());
      multiply(layer.weight, true, delta_[l], false, *below);
    }
  }
}

template <typename Scalar>
void BasicMlp<Scalar>::copy_parameters_from(const BasicMlp& source) {
  assert(same_shape(source));
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    layers_[l].weight = source.layers_[l].weight;
    layers_[l].bias = source.layers_[l].bias;
  }
}

template <typename Scalar>
void BasicMlp<Scalar>::polyak_update(const BasicMlp& source, Scalar tau) {
  assert(same_shape(source) && tau >= Scalar(0) && tau <= Scalar(1));
  const Scalar keep = Scalar(1) - tau;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    layers_[l].weight = tau * source.layers_[l].weight + keep * layers_[l].weight;
    layers_[l].bias = tau * source.layers_[l].bias + keep * layers_[l].bias;
  }
}

template <typename Scalar>
bool BasicMlp<Scalar>::all_finite() const {
  for (const auto& layer : layers_)
    if (!layer.weight.allFinite() || !layer.bias.allFinite()) return false;
  return true;
}

template <typename Scalar>
bool BasicMlp<Scalar>::same_shape(const BasicMlp& other) const {
  return sizes_ == other.sizes_ && activations() == other.activations();
}

template class BasicMlp<float>;
template class BasicMlp<double>;

}  // namespace fhdrl
