#include <fhdrl/core/error.hpp>
#include <fhdrl/nn/mlp.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace fhdrl {
namespace {

using MlpD = BasicMlp<double>;

TEST(Mlp, ForwardMatchesHandComputedNetwork) {
  Mlp net({2, 2, 1}, {Activation::relu(), Activation::tanh()});
  net.layer(0).weight << 1.0f, -1.0f, 0.5f, 2.0f;
  net.layer(0).bias << 0.0f, -1.0f;
  net.layer(1).weight << 1.0f, -0.5f;
  net.layer(1).bias << 0.25f;
  // x = (1, 3): h = relu(1-3, 0.5+6-1) = (0, 5.5); y = tanh(0 - 2.75 + 0.25) = tanh(-2.5).
  const float x[2] = {1.0f, 3.0f};
  float y = 0.0f;
  net.forward(x, &y);
  EXPECT_NEAR(y, std::tanh(-2.5), 1e-6);

  Eigen::MatrixXf batch(2, 2);
  batch << 1.0f, 2.0f, 3.0f, 0.0f;  // columns (1,3) and (2,0)
  const auto& out = net.forward(batch);
  ASSERT_EQ(out.rows(), 1);
  ASSERT_EQ(out.cols(), 2);
  EXPECT_NEAR(out(0, 0), std::tanh(-2.5), 1e-6);
  // (2,0): h = relu(2, 1 - 1) = (2, 0); y = tanh(2 + 0.25).
  EXPECT_NEAR(out(0, 1), std::tanh(2.25), 1e-6);
}

TEST(Mlp, ActivationsOnKnownValues) {
  for (const auto& [act, expect_neg, expect_pos] :
       {std::tuple{Activation::identity(), -2.0, 3.0}, std::tuple{Activation::relu(), 0.0, 3.0},
        std::tuple{Activation::leaky_relu(0.1f), -0.2, 3.0}, std::tuple{Activation::tanh(), std::tanh(-2.0), std::tanh(3.0)}}) {
    Mlp net({1, 1}, {act});
    net.layer(0).weight << 1.0f;
    const float neg = -2.0f, pos = 3.0f;
    float y = 0.0f;
    net.forward(&neg, &y);
    EXPECT_NEAR(y, expect_neg, 1e-6) << activation_name(act);
    net.forward(&pos, &y);
    EXPECT_NEAR(y, expect_pos, 1e-6) << activation_name(act);
  }
}

TEST(Mlp, SeededInitIsReproducibleAndWithinFanInBound) {
  Rng a(7), b(7), c(8);
  Mlp na({9, 5, 3}, {Activation::relu(), Activation::tanh()}, a);
  Mlp nb({9, 5, 3}, {Activation::relu(), Activation::tanh()}, b);
  Mlp nc({9, 5, 3}, {Activation::relu(), Activation::tanh()}, c);
  EXPECT_EQ(na.layer(0).weight, nb.layer(0).weight);
  EXPECT_NE(na.layer(0).weight, nc.layer(0).weight);
  EXPECT_LE(na.layer(0).weight.cwiseAbs().maxCoeff(), 1.0f / 3.0f);  // 1/sqrt(9)
  EXPECT_LE(na.layer(1).bias.cwiseAbs().maxCoeff(), 1.0f / std::sqrt(5.0f));
  // Uniform, not constant: the spread reaches a good part of the bound.
  EXPECT_GT(na.layer(0).weight.cwiseAbs().maxCoeff(), 0.2f);
  EXPECT_EQ(na.parameter_count(), 9u * 5 + 5 + 5 * 3 + 3);
}

TEST(Mlp, RejectsBadShapes) {
  EXPECT_THROW(Mlp({4}, {}), ParameterError);
  EXPECT_THROW(Mlp({4, 0, 2}, {Activation::relu(), Activation::tanh()}), ParameterError);
  EXPECT_THROW(Mlp({4, 2}, {Activation::relu(), Activation::tanh()}), ParameterError);
}

TEST(Mlp, CopyAndPolyak) {
  Rng rng(1);
  Mlp src({3, 4, 2}, {Activation::relu(), Activation::identity()}, rng);
  Mlp dst({3, 4, 2}, {Activation::relu(), Activation::identity()}, rng);
  const Eigen::MatrixXf before = dst.layer(1).weight;
  const Eigen::VectorXf bias_before = dst.layer(0).bias;
  dst.polyak_update(src, 0.25f);
  const Eigen::MatrixXf expected = 0.25f * src.layer(1).weight + 0.75f * before;
  EXPECT_TRUE(dst.layer(1).weight.isApprox(expected, 1e-6f));
  EXPECT_NEAR(dst.layer(0).bias[2], 0.25f * src.layer(0).bias[2] + 0.75f * bias_before[2], 1e-6f);
  dst.copy_parameters_from(src);
  EXPECT_EQ(dst.layer(0).weight, src.layer(0).weight);
  EXPECT_EQ(dst.layer(1).bias, src.layer(1).bias);
}

TEST(Mlp, AllFiniteDetectsNanAndInf) {
  Rng rng(2);
  Mlp net({3, 3, 1}, {Activation::relu(), Activation::identity()}, rng);
  EXPECT_TRUE(net.all_finite());
  net.layer(1).bias[0] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(net.all_finite());
  net.layer(1).bias[0] = 0.0f;
  net.layer(0).weight(1, 2) = std::nanf("");
  EXPECT_FALSE(net.all_finite());
}

TEST(Mlp, BatchedForwardEqualsSingleForward) {
  Rng rng(3);
  Mlp net({5, 7, 7, 2}, {Activation::leaky_relu(0.2f), Activation::relu(), Activation::tanh()}, rng);
  Eigen::MatrixXf x(5, 4);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.uniform(-2, 2));
  const Eigen::MatrixXf batch = net.forward(x);
  for (int j = 0; j < 4; ++j) {
    float y[2];
    net.forward(x.col(j).data(), y);
    EXPECT_NEAR(y[0], batch(0, j), 1e-6);
    EXPECT_NEAR(y[1], batch(1, j), 1e-6);
  }
}

// Loss L = sum(C .* f(X)) so dL/df = C; every gradient is compared with central differences.
class GradientCheck : public ::testing::TestWithParam<Activation> {};

TEST_P(GradientCheck, ParameterAndInputGradientsMatchFiniteDifferences) {
  const Activation hidden = GetParam();
  Rng rng(11);
  MlpD net({3, 5, 4, 2}, {hidden, hidden, hidden}, rng);
  MlpD::Matrix x(3, 4), c(2, 4);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.uniform(-1.5, 1.5);
  for (Eigen::Index i = 0; i < c.size(); ++i) c.data()[i] = rng.uniform(-1.0, 1.0);
  auto loss = [&](const MlpD::Matrix& input) { return (net.forward(input).array() * c.array()).sum(); };

  loss(x);
  MlpD::Matrix grad_x;
  net.backward(c, &grad_x);
  std::vector<MlpD::Matrix> grad_w;
  std::vector<MlpD::Vector> grad_b;
  for (int l = 0; l < net.layer_count(); ++l) {
    grad_w.push_back(net.layer(l).grad_weight);
    grad_b.push_back(net.layer(l).grad_bias);
  }

  const double h = 1e-6;
  auto central = [&](double& param) {
    const double saved = param;
    param = saved + h;
    const double up = loss(x);
    param = saved - h;
    const double down = loss(x);
    param = saved;
    return (up - down) / (2 * h);
  };
  const double tol = 1e-6;
  for (int l = 0; l < net.layer_count(); ++l) {
    auto& layer = net.layer(l);
    for (Eigen::Index i = 0; i < layer.weight.size(); ++i)
      EXPECT_NEAR(grad_w[l].data()[i], central(layer.weight.data()[i]), tol) << "layer " << l << " weight " << i;
    for (Eigen::Index i = 0; i < layer.bias.size(); ++i)
      EXPECT_NEAR(grad_b[l][i], central(layer.bias[i]), tol) << "layer " << l << " bias " << i;
  }
  double grad_norm = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(grad_x.data()[i], central(x.data()[i]), tol) << "input " << i;
    grad_norm += std::abs(grad_x.data()[i]);
  }
  EXPECT_GT(grad_norm, 1e-3);  // a dead network would pass the comparison trivially
}

INSTANTIATE_TEST_SUITE_P(AllActivations, GradientCheck,
                         ::testing::Values(Activation::identity(), Activation::relu(), Activation::leaky_relu(0.1f),
                                           Activation::tanh()),
                         [](const auto& info) {
                           std::string n = activation_name(info.param);
                           return n.substr(0, n.find(':'));
                         });

TEST(Mlp, FloatGradientAgreesWithDoubleGradient) {
  // The float network (used for training) runs the same backward code as the checked double one.
  Rng rng_f(5), rng_d(5);
  Mlp nf({4, 6, 1}, {Activation::tanh(), Activation::identity()}, rng_f);
  MlpD nd({4, 6, 1}, {Activation::tanh(), Activation::identity()}, rng_d);
  Eigen::MatrixXf x = Eigen::MatrixXf::Constant(4, 3, 0.5f);
  x(2, 1) = -1.0f;
  nf.forward(x);
  nd.forward(x.cast<double>());
  nf.backward(Eigen::MatrixXf::Ones(1, 3));
  nd.backward(MlpD::Matrix::Ones(1, 3));
  EXPECT_TRUE(nf.layer(0).grad_weight.cast<double>().isApprox(nd.layer(0).grad_weight, 1e-5));
}

TEST(Activation, NamesRoundTrip) {
  for (const auto& a : {Activation::identity(), Activation::relu(), Activation::tanh(), Activation::leaky_relu(0.3f)})
    EXPECT_EQ(parse_activation(activation_name(a), "f"), a);
  EXPECT_FLOAT_EQ(parse_activation("leaky_relu:0.25", "f").slope, 0.25f);
  EXPECT_THROW(parse_activation("sigmoid", "f"), ParameterError);
  EXPECT_THROW(parse_activation("leaky_relu:abc", "f"), ParameterError);
}

}  // namespace
}  // namespace fhdrl
