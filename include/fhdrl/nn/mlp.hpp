#pragma once
/// A multi-layer perceptron of dense layers on Eigen, with batched forward/backward for training
/// and an allocation-free single-sample forward for control loops.
#include <fhdrl/core/rng.hpp>
#include <fhdrl/nn/activation.hpp>

#include <Eigen/Core>
#include <vector>

namespace fhdrl {

/// One dense layer y = act(W x + b) with its gradient buffers (filled by backward()).
template <typename Scalar>
struct DenseLayer {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  Matrix weight;  ///< out x in
  Vector bias;    ///< out
  Activation activation;
  Matrix grad_weight;  ///< dLoss/dweight from the last backward()
  Vector grad_bias;    ///< dLoss/dbias from the last backward()
};

/// An MLP over column-major batches: a batch is a features x batch matrix, one sample per column.
/// Scalar is float for everything shipped; double exists for gradient checks.
template <typename Scalar>
class BasicMlp {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Layer = DenseLayer<Scalar>;

  BasicMlp() = default;
  /// layer_sizes = {inputs, hidden..., outputs}; activations has one entry per layer
  /// (layer_sizes.size() - 1). Weights and biases ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in)) as PyTorch's
  /// nn.Linear default, drawn from rng. Throws ParameterError for bad sizes.
  BasicMlp(std::vector<int> layer_sizes, std::vector<Activation> activations, Rng& rng);
  /// Same shape, all parameters zero (filled later, e.g. from a file).
  BasicMlp(std::vector<int> layer_sizes, std::vector<Activation> activations);

  /// Number of input features (unitless).
  int input_size() const { return sizes_.front(); }
  /// Number of outputs (unitless).
  int output_size() const { return sizes_.back(); }
  /// Number of dense layers (layer_sizes().size() - 1).
  int layer_count() const { return static_cast<int>(layers_.size()); }
  /// {inputs, hidden..., outputs}.
  const std::vector<int>& layer_sizes() const { return sizes_; }
  /// One activation per layer, input side first.
  std::vector<Activation> activations() const;
  /// Weights plus biases of all layers.
  std::size_t parameter_count() const;

  /// Layer i (0 = the one reading the input); weights may be edited in place.
  Layer& layer(int i) { return layers_[static_cast<std::size_t>(i)]; }
  const Layer& layer(int i) const { return layers_[static_cast<std::size_t>(i)]; }

  /// One sample, unitless features in, outputs out (input_size() / output_size() values).
  /// Uses preallocated buffers: no heap allocation. Not thread-safe on one object.
  void forward(const Scalar* input, Scalar* output);

  /// Batched forward, input is input_size() x batch; keeps the activations for backward().
  /// The returned reference is valid until the next forward call. Allocates only when the
  /// batch size changes.
  const Matrix& forward(const Eigen::Ref<const Matrix>& input);

  /// Backpropagates dLoss/doutput (output_size() x batch, for the last batched forward) into every
  /// layer's grad_weight/grad_bias (overwritten, not accumulated); fills dLoss/dinput
  /// (input_size() x batch) when grad_input is not null.
  void backward(const Eigen::Ref<const Matrix>& grad_output, Matrix* grad_input = nullptr);
  /// As backward(), but only dLoss/dinput (input_size() x batch) into grad_input: grad_weight and
  /// grad_bias are left as they were, which saves a third of the backward pass's arithmetic.
  void backward_input_only(const Eigen::Ref<const Matrix>& grad_output, Matrix& grad_input);

  /// Copies all parameters from a network of the same shape.
  void copy_parameters_from(const BasicMlp& source);
  /// Polyak averaging: this <- tau * source + (1 - tau) * this, tau in [0, 1].
  void polyak_update(const BasicMlp& source, Scalar tau);
  /// True when every weight and bias is finite.
  bool all_finite() const;
  /// Same layer sizes and activations.
  bool same_shape(const BasicMlp& other) const;

 private:
  void allocate_buffers();
  void backpropagate(const Eigen::Ref<const Matrix>& grad_output, Matrix* grad_input, bool parameter_gradients);

  std::vector<int> sizes_{0};
  std::vector<Layer> layers_;
  std::vector<Vector> single_;  // per-layer outputs of the single-sample forward
  Matrix batch_input_;
  std::vector<Matrix> pre_;   // per-layer W x + b of the last batch, kept for LeakyRelu layers only
  std::vector<Matrix> post_;  // per-layer act(W x + b) of the last batch
  std::vector<Matrix> delta_;  // per-layer dLoss/d(W x + b) of the last backward
};

extern template class BasicMlp<float>;
extern template class BasicMlp<double>;

using Mlp = BasicMlp<float>;

}  // namespace fhdrl
