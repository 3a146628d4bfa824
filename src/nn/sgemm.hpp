#pragma once
// Float matrix products of the batched (training) path of Mlp, on the widest kernel this CPU runs.
// Private to the nn module. The single-sample forward (inference, Td3Controller) never comes here:
// its rounding is pinned by the TD3 trials of the committed paper benchmark.

namespace fhdrl::detail {

/// A column-major float block: element (r, c) at data[r + c * ld]; ld >= rows.
struct ConstBlock {
  const float* data;
  int rows, cols, ld;
};
struct MutableBlock {
  float* data;
  int rows, cols, ld;
};

/// c = op(a) * op(b), op transposes when the flag says so; c must not overlap a or b and must
/// already have the product's shape. Allocation: Eigen's packing buffers, on the stack up to
/// 128 KiB each and on the heap beyond (the TD3 hidden layers' products need the heap), as the
/// Eigen products did before these kernels existed.
void sgemm(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c);

/// Which kernel sgemm runs on this CPU: "avx512f" (sgemm_avx512.cpp), "avx2+fma" (sgemm_avx2.cpp)
/// or "portable" (the build's default flags). Chosen once, at the first call.
const char* sgemm_kernel();

/// The kernels one by one, for tests that compare them. One that this build leaves out or this
/// CPU cannot run forwards to the next narrower one, so calling any of them is always safe.
void sgemm_portable(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c);
void sgemm_avx2(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c);
void sgemm_avx512(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c);

/// The raw kernels of sgemm_avx2.cpp / sgemm_avx512.cpp (only in builds that define
/// FHDRL_HAVE_AVX2_KERNEL / FHDRL_HAVE_AVX512_KERNEL): they assume the CPU has the instructions.
void sgemm_avx2_unchecked(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c);
void sgemm_avx512_unchecked(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c);

}  // namespace fhdrl::detail
