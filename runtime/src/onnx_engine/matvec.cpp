#include "onnx_engine/matvec.hpp"

#include <algorithm>

#if defined(__x86_64__)
#include <immintrin.h>
// GCC 12's AVX-512 intrinsics warn of their own undefined temporaries once
// inlined here (GCC bug 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace agv::onnx_rt {
namespace {

constexpr int kNarrow = 16;  // below this many outputs: dot products

void portable(const PackedMatVec& m, const float* x, float* y) {
  const Eigen::Map<const Eigen::VectorXf> in(x, m.K);
  if (m.by_rows) {
    Eigen::Map<Eigen::VectorXf>(y, m.N).noalias() =
        Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(m.w.data(), m.N, m.K) * in;
  } else {
    for (int n0 = 0; n0 < m.N; n0 += m.block) {  // each block a column-major matrix
      const int height = std::min(m.block, m.N - n0);
      Eigen::Map<Eigen::VectorXf>(y + n0, height).noalias() =
          Eigen::Map<const Eigen::MatrixXf>(m.w.data() + static_cast<std::size_t>(n0) * m.K, height, m.K) * in;
    }
  }
  if (!m.b.empty()) Eigen::Map<Eigen::VectorXf>(y, m.N) += Eigen::Map<const Eigen::VectorXf>(m.b.data(), m.N);
}

#if defined(__x86_64__)

// The vector operations the kernels need (matvec_kernels.inc), per set.
namespace avx512_ops {
using Vec = __m512;
using Mask = __mmask16;
constexpr int kWidth = 16;
#define AGV_OP __attribute__((target("avx512f"), always_inline)) inline
AGV_OP Vec zero() { return _mm512_setzero_ps(); }
AGV_OP Vec set1(float x) { return _mm512_set1_ps(x); }
AGV_OP Vec load(const float* p) { return _mm512_loadu_ps(p); }
AGV_OP Vec load(const float* p, Mask m) { return _mm512_maskz_loadu_ps(m, p); }
AGV_OP void store(float* p, Mask m, Vec v) { _mm512_mask_storeu_ps(p, m, v); }
AGV_OP void store(float* p, Vec v) { _mm512_storeu_ps(p, v); }
AGV_OP Vec fmadd(Vec a, Vec b, Vec c) { return _mm512_fmadd_ps(a, b, c); }
AGV_OP float sum(Vec v) { return _mm512_reduce_add_ps(v); }
AGV_OP Mask mask(int count) { return count >= 16 ? Mask(0xFFFF) : static_cast<Mask>((1u << count) - 1); }
#undef AGV_OP
}  // namespace avx512_ops

namespace avx2_ops {
using Vec = __m256;
using Mask = __m256i;
constexpr int kWidth = 8;
#define AGV_OP __attribute__((target("avx2,fma"), always_inline)) inline
AGV_OP Vec zero() { return _mm256_setzero_ps(); }
AGV_OP Vec set1(float x) { return _mm256_set1_ps(x); }
AGV_OP Vec load(const float* p) { return _mm256_loadu_ps(p); }
AGV_OP Vec load(const float* p, Mask m) { return _mm256_maskload_ps(p, m); }
AGV_OP void store(float* p, Mask m, Vec v) { _mm256_maskstore_ps(p, m, v); }
AGV_OP void store(float* p, Vec v) { _mm256_storeu_ps(p, v); }
AGV_OP Vec fmadd(Vec a, Vec b, Vec c) { return _mm256_fmadd_ps(a, b, c); }
AGV_OP float sum(Vec v) {
  const __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 t = _mm_add_ps(s, _mm_movehl_ps(s, s));
  return _mm_cvtss_f32(_mm_add_ss(t, _mm_shuffle_ps(t, t, 1)));
}
AGV_OP Mask mask(int count) { return _mm256_cmpgt_epi32(_mm256_set1_epi32(count), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)); }
#undef AGV_OP
}  // namespace avx2_ops

#define AGV_KERNEL_TARGET "avx512f"
#define AGV_KERNEL_NS avx512
#define AGV_KERNEL_OPS avx512_ops
#include "onnx_engine/matvec_kernels.inc"
#undef AGV_KERNEL_TARGET
#undef AGV_KERNEL_NS
#undef AGV_KERNEL_OPS

#define AGV_KERNEL_TARGET "avx2,fma"
#define AGV_KERNEL_NS avx2
#define AGV_KERNEL_OPS avx2_ops
#include "onnx_engine/matvec_kernels.inc"
#undef AGV_KERNEL_TARGET
#undef AGV_KERNEL_NS
#undef AGV_KERNEL_OPS

#endif

}  // namespace

Result<CpuIsa> matvec_isa(const std::string& wanted) {
  if (const Result<CpuIsa>& cap = max_cpu_isa(); !cap.ok()) return cap.status();
  if (wanted == "auto") {
    for (CpuIsa isa : {CpuIsa::avx512, CpuIsa::avx2})
      if (cpu_runs(isa)) return isa;
    return CpuIsa::portable;
  }
  for (CpuIsa isa : {CpuIsa::avx512, CpuIsa::avx2, CpuIsa::portable}) {
    if (wanted != to_string(isa)) continue;
    if (!cpu_runs(isa))
      return Status{StatusCode::unsupported, "kernels '" + wanted + "': this CPU does not have them, or AGV_MAX_CPU_ISA forbids them"};
    return isa;
  }
  return Status{StatusCode::invalid_argument, "kernels '" + wanted + "': expected auto, avx512, avx2 or portable"};
}

PackedMatVec pack_matvec(const Eigen::MatrixXf& W, const Eigen::VectorXf& b, CpuIsa isa) {
  PackedMatVec m;
  m.isa = isa;
  m.N = static_cast<int>(W.rows()), m.K = static_cast<int>(W.cols());
  m.by_rows = m.N < kNarrow;
  m.block = isa == CpuIsa::avx2 ? 64 : 128;  // 8 vector registers of accumulators
  m.w.resize(static_cast<std::size_t>(W.size()));
  std::size_t i = 0;
  if (m.by_rows) {
    for (int n = 0; n < m.N; ++n)
      for (int k = 0; k < m.K; ++k) m.w[i++] = W(n, k);
  } else {
    for (int n0 = 0; n0 < m.N; n0 += m.block)
      for (int k = 0; k < m.K; ++k)
        for (int n = n0; n < std::min(m.N, n0 + m.block); ++n) m.w[i++] = W(n, k);
  }
  m.b.assign(b.data(), b.data() + b.size());
  return m;
}

void PackedMatVec::run(const float* x, float* y) const {
#if defined(__x86_64__)
  if (isa == CpuIsa::avx512) return avx512::run(*this, x, y);
  if (isa == CpuIsa::avx2) return avx2::run(*this, x, y);
#endif
  portable(*this, x, y);
}

}  // namespace agv::onnx_rt
