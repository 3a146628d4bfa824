#include "nn/nn_test_util.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/learning/exploration_noise.hpp>
#include <fhdrl/learning/replay_buffer.hpp>
#include <fhdrl/learning/td3.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace fhdrl {
namespace {

TEST(ReplayBuffer, RingOverwritesOldestAndSamplesStoredTransitions) {
  ReplayBuffer buffer(3, 2, 1);
  for (int i = 0; i < 5; ++i) {
    const float s[2] = {static_cast<float>(i), 10.0f + i};
    const float a = 0.1f * i;
    const float s2[2] = {s[0] + 1, s[1] + 1};
    buffer.add(s, &a, static_cast<float>(-i), s2, i == 4);
  }
  EXPECT_EQ(buffer.size(), 3u);
  EXPECT_EQ(buffer.next_slot(), 2u);
  EXPECT_EQ(buffer.obs_data()[0], 3.0f);  // slot 0 holds transition 3, slot 1 transition 4
  EXPECT_EQ(buffer.obs_data()[2], 4.0f);
  EXPECT_EQ(buffer.obs_data()[4], 2.0f);

  Rng rng(9);
  TransitionBatch batch;
  buffer.sample(300, rng, batch);
  ASSERT_EQ(batch.obs.rows(), 2);
  ASSERT_EQ(batch.obs.cols(), 300);
  int seen[5] = {0, 0, 0, 0, 0};
  for (int j = 0; j < 300; ++j) {
    const int i = static_cast<int>(batch.obs(0, j));
    ASSERT_GE(i, 2);
    ++seen[i];
    // Every field of a sampled column belongs to the same transition.
    EXPECT_EQ(batch.obs(1, j), 10.0f + i);
    EXPECT_EQ(batch.next_obs(0, j), i + 1.0f);
    EXPECT_FLOAT_EQ(batch.action(0, j), 0.1f * i);
    EXPECT_EQ(batch.reward[j], -static_cast<float>(i));
    EXPECT_EQ(batch.done[j], i == 4 ? 1.0f : 0.0f);
  }
  for (int i = 2; i < 5; ++i) EXPECT_GT(seen[i], 60) << i;  // ~100 each when uniform

  Rng again(9);
  TransitionBatch batch2;
  buffer.sample(300, again, batch2);
  EXPECT_EQ(batch.obs, batch2.obs);
  EXPECT_THROW(ReplayBuffer(0, 2, 1), ParameterError);
}

TEST(ExplorationNoise, DecaysLinearlyThenStaysAtTheFloor) {
  ExplorationNoise noise{0.8, 0.2, 100};
  noise.validate();
  EXPECT_DOUBLE_EQ(noise.sigma(0), 0.8);
  EXPECT_DOUBLE_EQ(noise.sigma(50), 0.5);
  EXPECT_DOUBLE_EQ(noise.sigma(100), 0.2);
  EXPECT_DOUBLE_EQ(noise.sigma(1000), 0.2);
  Rng rng(1);
  float a[64];
  std::fill(a, a + 64, 0.9f);
  noise.apply(a, 64, 0, rng);
  EXPECT_LE(*std::max_element(a, a + 64), 1.0f);
  EXPECT_EQ(*std::max_element(a, a + 64), 1.0f);  // 0.9 + N(0, 0.8) exceeds 1 often: clipped
  EXPECT_LT(*std::min_element(a, a + 64), 0.9f);
  EXPECT_THROW((ExplorationNoise{0.1, 0.2, 10}.validate()), ParameterError);
}

TEST(Td3Config, DefaultsValidAndBadFieldsNamed) {
  Td3Config c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.actor_hidden.size(), 6u);
  EXPECT_EQ(c.critic_hidden.size(), 3u);
  c.tau = 0.0f;
  try {
    c.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "td3.tau");
  }
  c = Td3Config{};
  c.actor_hidden[2] = 0;
  EXPECT_THROW(c.validate(), ParameterError);
  c = Td3Config{};
  c.buffer_capacity = 10;
  EXPECT_THROW(c.validate(), ParameterError);
}

Td3Config linear_config() {
  Td3Config c;
  c.obs_dim = 2;
  c.act_dim = 1;
  c.actor_hidden = {};
  c.critic_hidden = {};  // Q(s, a) = w . (s, a) + b, set by hand below
  c.gamma = 0.9f;
  c.batch_size = 3;
  c.buffer_capacity = 8;
  return c;
}

TEST(Td3, CriticTargetTakesTheMinimumOfTheTwinTargets) {
  Rng rng(1);
  Td3 td3(linear_config(), rng);
  td3.critic1_target().layer(0).weight << 1.0f, 0.0f, 0.0f;  // Q1' = s0
  td3.critic1_target().layer(0).bias << 0.0f;
  td3.critic2_target().layer(0).weight << 0.0f, 1.0f, 0.0f;  // Q2' = s1 + 0.5
  td3.critic2_target().layer(0).bias << 0.5f;
  TransitionBatch b;
  b.next_obs.resize(2, 3);
  b.next_obs << 1.0f, 3.0f, 2.0f,  //
      2.0f, -1.0f, 0.0f;
  b.obs = b.next_obs;
  b.action = Eigen::MatrixXf::Zero(1, 3);
  b.reward.resize(3);
  b.reward << 1.0f, -1.0f, 5.0f;
  b.done.resize(3);
  b.done << 0.0f, 0.0f, 1.0f;
  Eigen::RowVectorXf y;
  td3.compute_critic_target(b, rng, y);
  ASSERT_EQ(y.size(), 3);
  EXPECT_NEAR(y[0], 1.0f + 0.9f * 1.0f, 1e-6);     // min(1, 2.5)
  EXPECT_NEAR(y[1], -1.0f + 0.9f * -0.5f, 1e-6);   // min(3, -0.5)
  EXPECT_NEAR(y[2], 5.0f, 1e-6);                    // terminal: no bootstrap
}

TEST(Td3, TargetPolicySmoothingIsClippedTwice) {
  Td3Config c = linear_config();
  c.policy_noise = 10.0f;  // so that nearly every draw hits the clip
  c.noise_clip = 0.3f;
  c.batch_size = 200;
  c.buffer_capacity = 200;
  Rng rng(2);
  Td3 td3(c, rng);
  for (Mlp* q : {&td3.critic1_target(), &td3.critic2_target()}) {
    q->layer(0).weight << 0.0f, 0.0f, 1.0f;  // Q' = a'
    q->layer(0).bias << 0.0f;
  }
  td3.actor_target().layer(0).weight.setZero();
  TransitionBatch b;
  b.next_obs = Eigen::MatrixXf::Zero(2, 200);
  b.reward = Eigen::RowVectorXf::Zero(200);
  b.done = Eigen::RowVectorXf::Zero(200);
  Eigen::RowVectorXf y;

  td3.actor_target().layer(0).bias << 0.0f;  // pi'(s') = 0, so a' = clip(noise, +-0.3)
  td3.compute_critic_target(b, rng, y);
  EXPECT_NEAR(y.maxCoeff(), 0.9f * 0.3f, 1e-6);
  EXPECT_NEAR(y.minCoeff(), -0.9f * 0.3f, 1e-6);

  td3.actor_target().layer(0).bias << 3.0f;  // pi'(s') = tanh(3) ~ 0.995: a' = clip(0.995 +- 0.3, -1, 1)
  td3.compute_critic_target(b, rng, y);
  EXPECT_NEAR(y.maxCoeff(), 0.9f * 1.0f, 1e-6);
  EXPECT_NEAR(y.minCoeff(), 0.9f * (std::tanh(3.0f) - 0.3f), 1e-5);
}

TEST(Td3, WaitsForABatchThenDelaysTheActor) {
  Td3Config c = linear_config();
  c.actor_hidden = {4};
  c.critic_hidden = {4};
  Rng rng(3);
  Td3 td3(c, rng);
  const float s[2] = {0.5f, -0.5f}, a = 0.2f;
  td3.add_transition(s, &a, 1.0f, s, false);
  const Td3Losses none = td3.update(rng);
  EXPECT_FALSE(none.critic_updated);
  EXPECT_TRUE(std::isnan(none.critic_loss));
  for (int i = 0; i < 4; ++i) td3.add_transition(s, &a, 1.0f, s, i == 0);

  const Eigen::MatrixXf actor0 = td3.actor().layer(0).weight;
  const Eigen::MatrixXf critic_target0 = td3.critic1_target().layer(0).weight;
  const Eigen::MatrixXf critic0 = td3.critic1().layer(0).weight;
  const Td3Losses first = td3.update(rng);
  EXPECT_TRUE(first.critic_updated);
  EXPECT_FALSE(first.actor_updated);
  EXPECT_TRUE(std::isnan(first.actor_loss));
  EXPECT_GT(first.critic_loss, 0.0f);
  EXPECT_EQ(td3.actor().layer(0).weight, actor0);
  EXPECT_EQ(td3.critic1_target().layer(0).weight, critic_target0);
  EXPECT_NE(td3.critic1().layer(0).weight, critic0);

  const Td3Losses second = td3.update(rng);
  EXPECT_TRUE(second.actor_updated);
  EXPECT_TRUE(std::isfinite(second.actor_loss));
  EXPECT_NE(td3.actor().layer(0).weight, actor0);
  // Polyak with tau = 0.003: the target moved, but only a little toward the online critic.
  const Eigen::MatrixXf moved = td3.critic1_target().layer(0).weight;
  EXPECT_NE(moved, critic_target0);
  const Eigen::MatrixXf expected = c.tau * td3.critic1().layer(0).weight + (1 - c.tau) * critic_target0;
  EXPECT_TRUE(moved.isApprox(expected, 1e-6f));
  EXPECT_EQ(td3.critic_updates(), 2);
  EXPECT_EQ(td3.actor_updates(), 1);
}

// 1-D toy: x' = clip(x + 0.1 a, -1, 1), r = -x'^2, 20-step episodes. Driving x to 0 is optimal.
struct Toy {
  static float step(float x, float a) { return std::clamp(x + 0.1f * a, -1.0f, 1.0f); }
};

double final_mean_abs_x(const std::function<float(float)>& policy) {
  double total = 0.0;
  int n = 0;
  for (float x0 = -0.9f; x0 < 0.95f; x0 += 0.2f) {
    float x = x0;
    for (int t = 0; t < 20; ++t) x = Toy::step(x, policy(x));
    total += std::abs(x);
    ++n;
  }
  return total / n;
}

TEST(Td3, LearnsToDriveTheToyStateToZero) {
  Td3Config c;
  c.obs_dim = 1;
  c.act_dim = 1;
  c.actor_hidden = {32, 32};
  c.critic_hidden = {32, 32};
  c.actor_lr = 1e-3f;
  c.critic_lr = 1e-3f;
  c.gamma = 0.9f;
  c.tau = 0.01f;
  c.batch_size = 64;
  c.buffer_capacity = 10000;
  Rng init(5), env(6), train(7);
  Td3 td3(c, init);
  const ExplorationNoise noise{0.6, 0.1, 2000};

  float x = static_cast<float>(env.uniform(-1, 1));
  for (int step = 0; step < 3000; ++step) {
    float a;
    if (step < 300) {
      a = static_cast<float>(env.uniform(-1, 1));
    } else {
      td3.act(&x, &a);
      noise.apply(&a, 1, step, env);
    }
    const float x2 = Toy::step(x, a);
    td3.add_transition(&x, &a, -x2 * x2, &x2, false);  // timeouts are not terminal
    x = (step + 1) % 20 == 0 ? static_cast<float>(env.uniform(-1, 1)) : x2;
    if (step >= 300) td3.update(train);
  }

  Rng random_policy(8);
  const double random = final_mean_abs_x([&](float) { return static_cast<float>(random_policy.uniform(-1, 1)); });
  const double learned = final_mean_abs_x([&](float s) {
    float a;
    td3.act(&s, &a);
    return a;
  });
  EXPECT_GT(random, 0.3);  // sanity: random actions barely move x from its start
  EXPECT_LT(learned, 0.1) << "random policy " << random;
  float push_left, push_right;
  const float right = 0.7f, left = -0.7f;
  td3.act(&right, &push_left);
  td3.act(&left, &push_right);
  EXPECT_LT(push_left, -0.5f);
  EXPECT_GT(push_right, 0.5f);
  EXPECT_TRUE(td3.actor().all_finite());
}

Td3Config resume_config() {
  Td3Config c;
  c.obs_dim = 3;
  c.act_dim = 2;
  c.actor_hidden = {8, 8};
  c.critic_hidden = {8};
  c.batch_size = 16;
  c.buffer_capacity = 40;  // small enough that the ring wraps during the test
  return c;
}

void train_steps(Td3& td3, Rng& data, Rng& train, int steps) {
  for (int i = 0; i < steps; ++i) {
    float s[3], a[2], s2[3];
    for (float& v : s) v = static_cast<float>(data.uniform(-1, 1));
    for (float& v : a) v = static_cast<float>(data.uniform(-1, 1));
    for (float& v : s2) v = static_cast<float>(data.uniform(-1, 1));
    td3.add_transition(s, a, static_cast<float>(data.normal()), s2, data.uniform() < 0.1);
    td3.update(train);
  }
}

void expect_identical(const Mlp& a, const Mlp& b, const char* what) {
  for (int l = 0; l < a.layer_count(); ++l) {
    EXPECT_EQ(a.layer(l).weight, b.layer(l).weight) << what << " layer " << l;
    EXPECT_EQ(a.layer(l).bias, b.layer(l).bias) << what << " layer " << l;
  }
}

TEST(Td3, ResumeFromCheckpointIsBitIdentical) {
  test::TempDir dir;
  const int total = 60, split = 27;
  Rng init_a(1), data_a(2), train_a(3);
  Td3 straight(resume_config(), init_a);
  train_steps(straight, data_a, train_a, total);

  Rng init_b(1), data_b(2), train_b(3);
  {
    Td3 first_half(resume_config(), init_b);
    train_steps(first_half, data_b, train_b, split);
    first_half.save_checkpoint(dir.file("ckpt"));
  }
  Rng other_init(99);  // a different init proves the load replaces every parameter
  Td3 resumed(resume_config(), other_init);
  resumed.load_checkpoint(dir.file("ckpt"));
  EXPECT_EQ(resumed.critic_updates(), split - 15);  // updates start once 16 transitions are stored
  train_steps(resumed, data_b, train_b, total - split);

  expect_identical(straight.actor(), resumed.actor(), "actor");
  expect_identical(straight.actor_target(), resumed.actor_target(), "actor_target");
  expect_identical(straight.critic1(), resumed.critic1(), "critic1");
  expect_identical(straight.critic2(), resumed.critic2(), "critic2");
  expect_identical(straight.critic1_target(), resumed.critic1_target(), "critic1_target");
  expect_identical(straight.critic2_target(), resumed.critic2_target(), "critic2_target");
  EXPECT_EQ(straight.actor_updates(), resumed.actor_updates());
  EXPECT_EQ(straight.buffer().obs_data(), resumed.buffer().obs_data());

  // Without the checkpoint the two runs differ, so the comparison above has teeth.
  Rng init_c(99), data_c(2), train_c(3);
  Td3 fresh(resume_config(), init_c);
  train_steps(fresh, data_c, train_c, total - split);
  EXPECT_NE(fresh.actor().layer(0).weight, straight.actor().layer(0).weight);
}

TEST(Td3, LoadRefusesAnotherArchitecture) {
  test::TempDir dir;
  Rng rng(1);
  Td3 td3(resume_config(), rng);
  td3.save_checkpoint(dir.file("ckpt"));
  Td3Config wider = resume_config();
  wider.actor_hidden = {8, 9};
  Td3 other(wider, rng);
  EXPECT_THROW(other.load_checkpoint(dir.file("ckpt")), FormatError);
  EXPECT_THROW(td3.load_checkpoint(dir.file("missing")), FileError);
}

}  // namespace
}  // namespace fhdrl
