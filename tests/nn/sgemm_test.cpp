// The training GEMM kernels (src/nn/sgemm.hpp, private to the nn module) against a double-precision
// reference, on the TD3 shapes and on odd ones that leave partial vector blocks.
#include "nn/sgemm.hpp"

#include <fhdrl/core/rng.hpp>
#include <fhdrl/nn/mlp.hpp>

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <string>

namespace fhdrl {
namespace {

using Kernel = void (*)(detail::ConstBlock, bool, detail::ConstBlock, bool, detail::MutableBlock);

Eigen::MatrixXf random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  Eigen::MatrixXf m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.uniform(-1, 1));
  return m;
}

detail::ConstBlock block(const Eigen::MatrixXf& m) {
  return {m.data(), static_cast<int>(m.rows()), static_cast<int>(m.cols()), static_cast<int>(m.rows())};
}

// c = op(a) op(b) for an m x n product over k, checked element by element against double.
void expect_product(Kernel kernel, const std::string& name, int m, int n, int k, bool ta, bool tb) {
  Rng rng(static_cast<std::uint64_t>(m * 131 + n * 17 + k));
  const Eigen::MatrixXf a = ta ? random_matrix(k, m, rng) : random_matrix(m, k, rng);
  const Eigen::MatrixXf b = tb ? random_matrix(n, k, rng) : random_matrix(k, n, rng);
  const Eigen::MatrixXd ad = a.cast<double>(), bd = b.cast<double>();
  const Eigen::MatrixXd expected = (ta ? Eigen::MatrixXd(ad.transpose()) : ad) * (tb ? Eigen::MatrixXd(bd.transpose()) : bd);
  Eigen::MatrixXf c = Eigen::MatrixXf::Constant(m, n, 99.0f);  // overwritten, not accumulated
  kernel(block(a), ta, block(b), tb, {c.data(), m, n, m});
  // Each term is below 1 in magnitude: float rounding of a k-term sum stays well under k * 1e-6.
  const double tolerance = 1e-6 * k;
  for (Eigen::Index i = 0; i < c.size(); ++i)
    ASSERT_NEAR(c.data()[i], expected.data()[i], tolerance) << name << " " << m << "x" << n << "x" << k << " ta "
                                                            << ta << " tb " << tb << " at " << i;
}

TEST(Sgemm, EveryKernelMatchesADoubleReference) {
  const std::pair<Kernel, const char*> kernels[] = {{detail::sgemm_portable, "portable"},
                                                    {detail::sgemm_avx2, "avx2"},
                                                    {detail::sgemm_avx512, "avx512"},
                                                    {detail::sgemm, "dispatched"}};
  // TD3: first critic layer, hidden layers, output layers; then sizes off every vector width.
  const int shapes[][3] = {{256, 128, 366}, {256, 128, 256}, {1, 128, 256}, {2, 128, 256},
                           {256, 256, 128}, {366, 128, 256}, {37, 23, 19},  {5, 3, 2}};
  for (const auto& [kernel, name] : kernels) {
    for (const auto& s : shapes) {
      for (int t = 0; t < 4; ++t) expect_product(kernel, name, s[0], s[1], s[2], t & 1, t & 2);
    }
  }
  const std::string chosen = detail::sgemm_kernel();
  EXPECT_TRUE(chosen == "avx512f" || chosen == "avx2+fma" || chosen == "portable") << chosen;
}

TEST(Sgemm, TrainingSizedBatchedForwardAgreesWithTheSingleSampleForward) {
  // Large enough that the batched path runs the SIMD GEMM while the single-sample one does not.
  Rng rng(11);
  Mlp net({366, 256, 256, 1}, {Activation::relu(), Activation::relu(), Activation::identity()}, rng);
  const Eigen::MatrixXf x = random_matrix(366, 128, rng);
  const Eigen::MatrixXf batch = net.forward(x);
  for (int j = 0; j < 128; ++j) {
    float y = 0.0f;
    net.forward(x.col(j).data(), &y);
    ASSERT_NEAR(y, batch(0, j), 1e-4f * (1.0f + std::abs(y))) << j;
  }
}

TEST(Sgemm, InputOnlyBackwardGivesTheSameInputGradientAndKeepsParameterGradients) {
  Rng rng(12);
  Mlp net({6, 9, 9, 1}, {Activation::relu(), Activation::tanh(), Activation::identity()}, rng);
  const Eigen::MatrixXf x = random_matrix(6, 5, rng);
  const Eigen::MatrixXf g = random_matrix(1, 5, rng);
  net.forward(x);
  Eigen::MatrixXf full_input_grad;
  net.backward(g, &full_input_grad);
  const Eigen::MatrixXf kept = net.layer(0).grad_weight;

  Eigen::MatrixXf input_grad;
  net.forward(x);
  net.backward_input_only(2.0f * g, input_grad);
  EXPECT_TRUE(input_grad.isApprox(2.0f * full_input_grad, 1e-6f));
  EXPECT_EQ(net.layer(0).grad_weight, kept);  // from the first backward, untouched
}

}  // namespace
}  // namespace fhdrl
