// The AVX-512F float GEMM: 16-float vectors, about 1.6x the AVX2 kernel on the TD3 sizes.
// CMakeLists.txt compiles this one file with -mavx512f -mfma and defines FHDRL_HAVE_AVX512_KERNEL
// when FHDRL_LEARNER_SIMD is on and the compiler takes the flags; sgemm.cpp calls it only after
// checking the CPU at run time.
//
// Eigen is included under another namespace name, for the reason given in sgemm_avx2.cpp: its
// instances here must not be merged by the linker with the default-flag ones of other files.
#include "nn/sgemm.hpp"

#if defined(FHDRL_HAVE_AVX512_KERNEL)

#if !defined(__AVX512F__) || !defined(__FMA__)
#error "sgemm_avx512.cpp must be compiled with -mavx512f -mfma (see CMakeLists.txt)"
#endif
#ifdef EIGEN_CORE_H
#error "Eigen was included before the rename: this file must not include a header that pulls in Eigen"
#endif

#define Eigen fhdrl_eigen_avx512
#include <Eigen/Core>
#undef Eigen

namespace fhdrl::detail {

namespace eigen = ::fhdrl_eigen_avx512;
#include "nn/sgemm_eigen.inl"

void sgemm_avx512_unchecked(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c) {
  eigen_sgemm(a, transpose_a, b, transpose_b, c);
}

}  // namespace fhdrl::detail

#endif  // FHDRL_HAVE_AVX512_KERNEL
