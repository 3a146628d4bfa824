#include <fhdrl/core/error.hpp>
#include <fhdrl/nn/adam.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace fhdrl {
namespace {

TEST(Adam, TwoStepsMatchTextbookFormula) {
  Mlp net({1, 1}, {Activation::identity()});
  net.layer(0).weight << 1.0f;
  net.layer(0).bias << 0.0f;
  AdamConfig config;
  config.learning_rate = 0.1f;
  Adam adam(net, config);

  const double grads[2] = {0.5, -2.0};
  double w = 1.0, m = 0.0, v = 0.0;
  for (int t = 1; t <= 2; ++t) {
    net.layer(0).grad_weight << static_cast<float>(grads[t - 1]);
    net.layer(0).grad_bias << 0.0f;
    adam.step(net);
    const double g = grads[t - 1];
    m = 0.9 * m + 0.1 * g;
    v = 0.999 * v + 0.001 * g * g;
    const double m_hat = m / (1 - std::pow(0.9, t)), v_hat = v / (1 - std::pow(0.999, t));
    w -= 0.1 * m_hat / (std::sqrt(v_hat) + 1e-8);
    EXPECT_NEAR(net.layer(0).weight(0, 0), w, 1e-6) << "step " << t;
  }
  // Step 1 of Adam moves by ~lr whatever the gradient's scale: 1 - 0.1 = 0.9, then further.
  EXPECT_EQ(adam.step_count(), 2);
  EXPECT_NEAR(net.layer(0).bias[0], 0.0f, 1e-12);
}

TEST(Adam, MinimisesAQuadratic) {
  Rng rng(3);
  Mlp net({2, 1}, {Activation::identity()}, rng);
  Adam adam(net, AdamConfig{0.05f});
  // f(w, b) = (w0 - 1)^2 + (w1 + 2)^2 + (b - 0.5)^2
  for (int i = 0; i < 2000; ++i) {
    auto& l = net.layer(0);
    l.grad_weight << 2 * (l.weight(0, 0) - 1), 2 * (l.weight(0, 1) + 2);
    l.grad_bias << 2 * (l.bias[0] - 0.5f);
    adam.step(net);
  }
  EXPECT_NEAR(net.layer(0).weight(0, 0), 1.0f, 1e-2);
  EXPECT_NEAR(net.layer(0).weight(0, 1), -2.0f, 1e-2);
  EXPECT_NEAR(net.layer(0).bias[0], 0.5f, 1e-2);
}

TEST(Adam, ValidateNamesTheField) {
  AdamConfig c;
  c.beta2 = 1.0f;
  try {
    c.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "adam.beta2");
  }
  c = AdamConfig{};
  c.learning_rate = -1.0f;
  EXPECT_THROW(c.validate(), ParameterError);
}

}  // namespace
}  // namespace fhdrl
