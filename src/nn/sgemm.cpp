#include "nn/sgemm.hpp"

#include <Eigen/Core>

namespace fhdrl::detail {

namespace eigen = ::Eigen;
#include "nn/sgemm_eigen.inl"

namespace {

enum class Kernel { Portable, Avx2, Avx512 };

// __builtin_cpu_supports also checks that the OS saves the vector registers (XCR0). Each answer
// is computed once (function-local statics: the first caller runs the check, not static init).
#if defined(FHDRL_HAVE_AVX2_KERNEL)
bool cpu_has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}
#endif
#if defined(FHDRL_HAVE_AVX512_KERNEL)
bool cpu_has_avx512() {
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("fma");
  return yes;
}
#endif

Kernel widest_kernel() {
#if defined(FHDRL_HAVE_AVX512_KERNEL)
  if (cpu_has_avx512()) return Kernel::Avx512;
#endif
#if defined(FHDRL_HAVE_AVX2_KERNEL)
  if (cpu_has_avx2()) return Kernel::Avx2;
#endif
  return Kernel::Portable;
}

Kernel kernel() {
  static const Kernel chosen = widest_kernel();
  return chosen;
}

}  // namespace

void sgemm_portable(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c) {
  eigen_sgemm(a, transpose_a, b, transpose_b, c);
}

void sgemm_avx2(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c) {
#if defined(FHDRL_HAVE_AVX2_KERNEL)
  if (cpu_has_avx2()) {
    sgemm_avx2_unchecked(a, transpose_a, b, transpose_b, c);
    return;
  }
#endif
  sgemm_portable(a, transpose_a, b, transpose_b, c);
}

void sgemm_avx512(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c) {
#if defined(FHDRL_HAVE_AVX512_KERNEL)
  if (cpu_has_avx512()) {
    sgemm_avx512_unchecked(a, transpose_a, b, transpose_b, c);
    return;
  }
#endif
  sgemm_avx2(a, transpose_a, b, transpose_b, c);
}

void sgemm(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c) {
  // kernel() only returns a kernel that this build has and this CPU runs.
  switch (kernel()) {
#if defined(FHDRL_HAVE_AVX512_KERNEL)
    case Kernel::Avx512: sgemm_avx512_unchecked(a, transpose_a, b, transpose_b, c); return;
#endif
#if defined(FHDRL_HAVE_AVX2_KERNEL)
    case Kernel::Avx2: sgemm_avx2_unchecked(a, transpose_a, b, transpose_b, c); return;
#endif
    default: break;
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
