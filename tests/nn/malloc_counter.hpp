#pragma once
// Counts every heap allocation of the process by interposing malloc (Eigen allocates with
// std::malloc, not operator new, so an operator-new counter alone would miss it). The
// interposition forwards to glibc's __libc_malloc; under AddressSanitizer, which owns malloc,
// the counter is left out (FHDRL_COUNT_MALLOC 0) and the tests skip. Include it from exactly one
// source file of a test executable: it defines malloc itself.
#include <atomic>
#include <cstddef>
#include <cstdlib>  // declares malloc & co. before the definitions below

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


namespace fhdrl::test {

inline long malloc_calls() {
#if FHDRL_COUNT_MALLOC
  return g_malloc_calls.load();
#else
  return 0;
#endif
}

}  // namespace fhdrl::test
