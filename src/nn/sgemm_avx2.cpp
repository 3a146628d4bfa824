// The AVX2+FMA float GEMM. CMakeLists.txt compiles this one file with -mavx2 -mfma and defines
// FHDRL_HAVE_AVX2_KERNEL when FHDRL_LEARNER_SIMD is on and the compiler takes the flags; sgemm.cpp
// calls it only after checking the CPU at run time.
//
// Eigen is included under another namespace name here. Its templates instantiated in this file
// (the GEMM kernels, but also small inline helpers such as pmadd<Packet4f>) would otherwise have
// the same mangled names as the SSE2 instances every other file emits, and the linker keeps one
// copy of each: the inference path could end up running FMA code (different rounding, and an
// illegal instruction on a CPU without AVX2), or this file could run SSE2 code. Renamed, they are
// separate symbols and nothing is shared (docs/design/performance.md, "TD3 update").
#include "nn/sgemm.hpp"

#if defined(FHDRL_HAVE_AVX2_KERNEL)

#if !defined(__AVX2__) || !defined(__FMA__)
#error "sgemm_avx2.cpp must be compiled with -mavx2 -mfma (see CMakeLists.txt)"
#endif
#ifdef EIGEN_CORE_H
#error "Eigen was included before the rename: this file must not include a header that pulls in Eigen"
#endif

#define Eigen fhdrl_eigen_avx2
#include <Eigen/Core>
#undef Eigen

namespace fhdrl::detail {

namespace eigen = ::fhdrl_eigen_avx2;
#include "nn/sgemm_eigen.inl"

void sgemm_avx2_unchecked(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c) {
  eigen_sgemm(a, transpose_a, b, transpose_b, c);
}

}  // namespace fhdrl::detail

#endif  // FHDRL_HAVE_AVX2_KERNEL
