// The body of both sgemm kernels, included once by sgemm.cpp (default flags) and once by
// sgemm_avx2.cpp (AVX2+FMA), each after defining the namespace alias `eigen` for its Eigen.
// Not a header: every inclusion is meant to produce its own copy inside an unnamed namespace.
namespace {

using Stride = eigen::OuterStride<>;
using ConstMap = eigen::Map<const eigen::MatrixXf, 0, Stride>;
using MutableMap = eigen::Map<eigen::MatrixXf, 0, Stride>;

ConstMap view(ConstBlock b) { return ConstMap(b.data, b.rows, b.cols, Stride(b.ld)); }
MutableMap view(MutableBlock b) { return MutableMap(b.data, b.rows, b.cols, Stride(b.ld)); }

void eigen_sgemm(ConstBlock a, bool transpose_a, ConstBlock b, bool transpose_b, MutableBlock c) {
  MutableMap out = view(c);
  if (!transpose_a && !transpose_b) {
    out.noalias() = view(a) * view(b);
  } else if (!transpose_a) {
    out.noalias() = view(a) * view(b).transpose();
  } else if (!transpose_b) {
    out.noalias() = view(a).transpose() * view(b);
  } else {
    out.noalias() = view(a).transpose() * view(b).transpose();
  }
}

}  // namespace
