// A TD3 update allocates nothing once warmed up: the malloc counter of nn/malloc_counter.hpp.
#include <fhdrl/learning/td3.hpp>

#include <gtest/gtest.h>

#include <vector>

// Last: it defines malloc & co., after every header that declares them.
#include "nn/malloc_counter.hpp"

namespace fhdrl {
namespace {

using test::malloc_calls;

TEST(NoAllocation, Td3UpdateAfterWarmup) {
  if (!FHDRL_COUNT_MALLOC) GTEST_SKIP() << "malloc is owned by the sanitizer runtime";
  Td3Config config;
  config.obs_dim = 6;
  config.act_dim = 2;
  config.actor_hidden = {8, 8};
  config.critic_hidden = {8};
  config.batch_size = 16;
  config.buffer_capacity = 64;
  Rng rng(4);
  Td3 td3(config, rng);
  std::vector<float> s(6, 0.1f), s2(6, 0.2f);
  float a[2] = {0.5f, -0.5f};
  for (int i = 0; i < 32; ++i) td3.add_transition(s.data(), a, 1.0f, s2.data(), i % 7 == 0);
  td3.update(rng);
  td3.update(rng);  // both the critic-only and the actor path have run once
  const long before = malloc_calls();
  for (int i = 0; i < 4; ++i) td3.update(rng);
  td3.act(s.data(), a);
  EXPECT_EQ(malloc_calls() - before, 0);
}

}  // namespace
}  // namespace fhdrl
