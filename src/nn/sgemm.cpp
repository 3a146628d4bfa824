#include "nn/sgemm.hpp"

#include <Eigen/Core>

namespace fhdrl::detail {

namespace eigen = ::Eigen;
#include "nn/sgemm_eigen.inl"

namespace {

enum class Kernel { Portable, Avx2, Avx512 };

// __builtin_cpu_supports also checks that the OS saves the vector registers (XCR0).
Kernel widest_kernel() {
#if defined(FHDRL_HAVE_AVX512_KERNEL)
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("fma")) return Kernel::Avx512;
#endif
#if defined(FHDRL_HAVE_AVX2_KERNEL)
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return Kernel::Avx2;
#endif
  return Kernel::Portable;
}

// Decided once, by the first caller (a function-local static, so static init order does not matter).
Kernel kernel() {
  static const Kernel chosen = widest_kernel();
  return chosen;
}

}  // namespace

void sgemm_portable(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c) {
  eigen_sgemm(a, transpose_a, b, transpose_b, c);
}

// A kernel this build leaves out (FHDRL_LEARNER_SIMD=OFF, a compiler without the flags) still
// links, as the next narrower one.
#if !defined(FHDRL_HAVE_AVX2_KERNEL)
void sgemm_avx2(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c) {
  sgemm_portable(a, transpose_a, b, transpose_b, c);
}
#endif
#if !defined(FHDRL_HAVE_AVX512_KERNEL)
void sgemm_avx512(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c) {
  sgemm_avx2(a, transpose_a, b, transpose_b, c);
}
#endif

void sgemm(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c) {
  switch (kernel()) {
    case Kernel::Avx512: sgemm_avx512(a, transpose_a, b, transpose_b, c); return;
    case Kernel::Avx2: sgemm_avx2(a, transpose_a, b, transpose_b, c); return;
    case Kernel::Portable: break;
  }
  sgemm_portable(a, transpose_a, b, transpose_b, c);
}

const char* sgemm_kernel() {
  switch (kernel()) {
    case Kernel::Avx512: return "avx512f";
    case Kernel::Avx2: return "avx2+fma";
    case Kernel::Portable: break;
  }
  return "portable";
}

}  // namespace fhdrl::detail
