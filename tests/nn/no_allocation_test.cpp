// Hot paths of nn allocate nothing per call: the malloc counter of nn/malloc_counter.hpp.
#include <fhdrl/nn/mlp.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

// Last: it defines malloc & co., after every header that declares them.
#include "nn/malloc_counter.hpp"

namespace fhdrl {
namespace {

using test::malloc_calls;

TEST(NoAllocation, CounterSeesEigenAndNewAllocations) {
  if (!FHDRL_COUNT_MALLOC) GTEST_SKIP() << "malloc is owned by the sanitizer runtime";
  long before = malloc_calls();
  Eigen::VectorXf v(1000);
  v.setZero();
  EXPECT_GE(malloc_calls() - before, 1);
  before = malloc_calls();
  int* volatile p = new int(3);  // volatile: the compiler may not elide this new/delete pair
  delete p;
  EXPECT_GE(malloc_calls() - before, 1);
}

TEST(NoAllocation, SingleSampleForwardOfShippedArchitecture) {
  if (!FHDRL_COUNT_MALLOC) GTEST_SKIP() << "malloc is owned by the sanitizer runtime";
  Rng rng(1);
  // The shipped actor architecture: 364 -> 6 x 256 -> 2 (the TD3 defaults of fhdrl::learning).
  const int obs_dim = 364;
  const std::vector<int> sizes{obs_dim, 256, 256, 256, 256, 256, 256, 2};
  std::vector<Activation> acts(6, Activation::leaky_relu(0.1f));
  acts.push_back(Activation::tanh());
  Mlp actor(sizes, acts, rng);
  std::vector<float> obs(static_cast<std::size_t>(obs_dim), 0.3f);
  float action[2] = {0, 0};
  actor.forward(obs.data(), action);
  const long before = malloc_calls();
  for (int i = 0; i < 10; ++i) actor.forward(obs.data(), action);
  EXPECT_EQ(malloc_calls() - before, 0);
  EXPECT_TRUE(std::isfinite(action[0]) && std::isfinite(action[1]));
}

}  // namespace
}  // namespace fhdrl
