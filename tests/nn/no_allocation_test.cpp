// Counts every heap allocation of the process by interposing malloc (Eigen allocates with
// std::malloc, not operator new, so an operator-new counter alone would miss it). The
// interposition forwards to glibc's __libc_malloc; under AddressSanitizer, which owns malloc,
// the counter is left out and the tests skip.
#include <fhdrl/nn/mlp.hpp>
#include <fhdrl/nn/td3.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define FHDRL_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FHDRL_COUNT_MALLOC 0
#endif
#endif
#if !defined(FHDRL_COUNT_MALLOC) && defined(__GLIBC__)
#define FHDRL_COUNT_MALLOC 1
#endif
#ifndef FHDRL_COUNT_MALLOC
#define FHDRL_COUNT_MALLOC 0
#endif

#if FHDRL_COUNT_MALLOC
namespace {
std::atomic<long> g_malloc_calls{0};
}
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t n, std::size_t size);
extern "C" void* __libc_realloc(void* p, std::size_t size);
extern "C" void* __libc_memalign(std::size_t alignment, std::size_t size);
extern "C" void* malloc(std::size_t size) {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
extern "C" int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  void* p = __libc_memalign(alignment, size);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
extern "C" void* aligned_alloc(std::size_t alignment, std::size_t size) {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
#endif

namespace fhdrl {
namespace {

long malloc_calls() {
#if FHDRL_COUNT_MALLOC
  return g_malloc_calls.load();
#else
  return 0;
#endif
}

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
  Td3Config config;  // the shipped 364 -> 6 x 256 -> 2 actor
  std::vector<int> sizes{config.obs_dim};
  sizes.insert(sizes.end(), config.actor_hidden.begin(), config.actor_hidden.end());
  sizes.push_back(config.act_dim);
  std::vector<Activation> acts(config.actor_hidden.size(), Activation::leaky_relu(0.1f));
  acts.push_back(Activation::tanh());
  Mlp actor(sizes, acts, rng);
  std::vector<float> obs(static_cast<std::size_t>(config.obs_dim), 0.3f);
  float action[2] = {0, 0};
  actor.forward(obs.data(), action);
  const long before = malloc_calls();
  for (int i = 0; i < 10; ++i) actor.forward(obs.data(), action);
  EXPECT_EQ(malloc_calls() - before, 0);
  EXPECT_TRUE(std::isfinite(action[0]) && std::isfinite(action[1]));
}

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
