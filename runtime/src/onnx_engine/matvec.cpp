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

// --- AVX-512F: 16 floats a vector ---

// Outputs [n0, n0 + 16 V) (the last vector masked), accumulated over all of k.
template <int V>
__attribute__((target("avx512f"))) void columns512(const PackedMatVec& m, const float* x, float* y, int n0, __mmask16 last) {
  __m512 acc[V];
  for (int v = 0; v < V; ++v) {
    const __mmask16 mask = v == V - 1 ? last : 0xFFFF;
    acc[v] = m.b.empty() ? _mm512_setzero_ps() : _mm512_maskz_loadu_ps(mask, m.b.data() + n0 + 16 * v);
  }
  const int height = std::min(m.block, m.N - n0);
  const float* col = m.w.data() + static_cast<std::size_t>(n0) * m.K;  // the block's first column
  for (int k = 0; k < m.K; ++k, col += height) {
    const __m512 xk = _mm512_set1_ps(x[k]);
    for (int v = 0; v < V; ++v) acc[v] = _mm512_fmadd_ps(xk, _mm512_maskz_loadu_ps(v == V - 1 ? last : 0xFFFF, col + 16 * v), acc[v]);
  }
  for (int v = 0; v < V; ++v) _mm512_mask_storeu_ps(y + n0 + 16 * v, v == V - 1 ? last : 0xFFFF, acc[v]);
}

__attribute__((target("avx512f"))) void by_rows512(const PackedMatVec& m, const float* x, float* y) {
  for (int n = 0; n < m.N; ++n) {
    const float* row = m.w.data() + static_cast<std::size_t>(n) * m.K;
    __m512 a0 = _mm512_setzero_ps(), a1 = _mm512_setzero_ps();
    int k = 0;
    for (; k + 32 <= m.K; k += 32) {
      a0 = _mm512_fmadd_ps(_mm512_loadu_ps(row + k), _mm512_loadu_ps(x + k), a0);
      a1 = _mm512_fmadd_ps(_mm512_loadu_ps(row + k + 16), _mm512_loadu_ps(x + k + 16), a1);
    }
    for (; k < m.K; k += 16) {
      const __mmask16 mask = m.K - k >= 16 ? 0xFFFF : static_cast<__mmask16>((1u << (m.K - k)) - 1);
      a0 = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(mask, row + k), _mm512_maskz_loadu_ps(mask, x + k), a0);
    }
    y[n] = _mm512_reduce_add_ps(_mm512_add_ps(a0, a1)) + (m.b.empty() ? 0.0f : m.b[n]);
  }
}

__attribute__((target("avx512f"))) void avx512(const PackedMatVec& m, const float* x, float* y) {
  if (m.by_rows) return by_rows512(m, x, y);
  int n0 = 0;
  for (; n0 + 128 <= m.N; n0 += 128) columns512<8>(m, x, y, n0, 0xFFFF);
  const int rest = m.N - n0;
  if (rest == 0) return;
  const int vectors = (rest + 15) / 16;
  const __mmask16 last = rest % 16 == 0 ? 0xFFFF : static_cast<__mmask16>((1u << (rest % 16)) - 1);
  switch (vectors) {
    case 1: return columns512<1>(m, x, y, n0, last);
    case 2: return columns512<2>(m, x, y, n0, last);
    case 3: return columns512<3>(m, x, y, n0, last);
    case 4: return columns512<4>(m, x, y, n0, last);
    case 5: return columns512<5>(m, x, y, n0, last);
    case 6: return columns512<6>(m, x, y, n0, last);
    case 7: return columns512<7>(m, x, y, n0, last);
    default: return columns512<8>(m, x, y, n0, last);
  }
}

// --- AVX2 + FMA: 8 floats a vector ---

__attribute__((target("avx2,fma"))) __m256i mask256(int count) {
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(count), lanes);
}

template <int V>
__attribute__((target("avx2,fma"))) void columns256(const PackedMatVec& m, const float* x, float* y, int n0, int last_count) {
  const __m256i last = mask256(last_count), all = mask256(8);
  __m256 acc[V];
  for (int v = 0; v < V; ++v)
    acc[v] = m.b.empty() ? _mm256_setzero_ps() : _mm256_maskload_ps(m.b.data() + n0 + 8 * v, v == V - 1 ? last : all);
  const int height = std::min(m.block, m.N - n0);
  const float* col = m.w.data() + static_cast<std::size_t>(n0) * m.K;  // the block's first column
  for (int k = 0; k < m.K; ++k, col += height) {
    const __m256 xk = _mm256_broadcast_ss(x + k);
    for (int v = 0; v < V; ++v) acc[v] = _mm256_fmadd_ps(xk, _mm256_maskload_ps(col + 8 * v, v == V - 1 ? last : all), acc[v]);
  }
  for (int v = 0; v < V; ++v) _mm256_maskstore_ps(y + n0 + 8 * v, v == V - 1 ? last : all, acc[v]);
}

__attribute__((target("avx2,fma"))) float sum256(__m256 v) {
  const __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 t = _mm_add_ps(s, _mm_movehl_ps(s, s));
  return _mm_cvtss_f32(_mm_add_ss(t, _mm_shuffle_ps(t, t, 1)));
}

__attribute__((target("avx2,fma"))) void by_rows256(const PackedMatVec& m, const float* x, float* y) {
  for (int n = 0; n < m.N; ++n) {
    const float* row = m.w.data() + static_cast<std::size_t>(n) * m.K;
    __m256 a0 = _mm256_setzero_ps(), a1 = _mm256_setzero_ps();
    int k = 0;
    for (; k + 16 <= m.K; k += 16) {
      a0 = _mm256_fmadd_ps(_mm256_loadu_ps(row + k), _mm256_loadu_ps(x + k), a0);
      a1 = _mm256_fmadd_ps(_mm256_loadu_ps(row + k + 8), _mm256_loadu_ps(x + k + 8), a1);
    }
    for (; k < m.K; k += 8) {
      const __m256i mask = mask256(m.K - k);
      a0 = _mm256_fmadd_ps(_mm256_maskload_ps(row + k, mask), _mm256_maskload_ps(x + k, mask), a0);
    }
    y[n] = sum256(_mm256_add_ps(a0, a1)) + (m.b.empty() ? 0.0f : m.b[n]);
  }
}

__attribute__((target("avx2,fma"))) void avx2(const PackedMatVec& m, const float* x, float* y) {
  if (m.by_rows) return by_rows256(m, x, y);
  int n0 = 0;
  for (; n0 + 64 <= m.N; n0 += 64) columns256<8>(m, x, y, n0, 8);
  const int rest = m.N - n0;
  if (rest == 0) return;
  const int vectors = (rest + 7) / 8, last = rest % 8 == 0 ? 8 : rest % 8;
  switch (vectors) {
    case 1: return columns256<1>(m, x, y, n0, last);
    case 2: return columns256<2>(m, x, y, n0, last);
    case 3: return columns256<3>(m, x, y, n0, last);
    case 4: return columns256<4>(m, x, y, n0, last);
    case 5: return columns256<5>(m, x, y, n0, last);
    case 6: return columns256<6>(m, x, y, n0, last);
    case 7: return columns256<7>(m, x, y, n0, last);
    default: return columns256<8>(m, x, y, n0, last);
  }
}

bool cpu_has(MatVecIsa isa) {
  switch (isa) {
    case MatVecIsa::avx512: return __builtin_cpu_supports("avx512f");
    case MatVecIsa::avx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case MatVecIsa::portable: return true;
  }
  return false;
}

#else
bool cpu_has(MatVecIsa isa) { return isa == MatVecIsa::portable; }
#endif

}  // namespace

const char* to_string(MatVecIsa isa) {
  switch (isa) {
    case MatVecIsa::avx512: return "avx512";
    case MatVecIsa::avx2: return "avx2";
    case MatVecIsa::portable: return "portable";
  }
  return "unknown";
}

Result<MatVecIsa> matvec_isa(const std::string& wanted) {
  if (wanted == "auto") {
    for (MatVecIsa isa : {MatVecIsa::avx512, MatVecIsa::avx2})
      if (cpu_has(isa)) return isa;
    return MatVecIsa::portable;
  }
  for (MatVecIsa isa : {MatVecIsa::avx512, MatVecIsa::avx2, MatVecIsa::portable}) {
    if (wanted != to_string(isa)) continue;
    if (!cpu_has(isa)) return Status{StatusCode::unsupported, "kernels '" + wanted + "': this CPU does not have them"};
    return isa;
  }
  return Status{StatusCode::invalid_argument, "kernels '" + wanted + "': expected auto, avx512, avx2 or portable"};
}

PackedMatVec pack_matvec(const Eigen::MatrixXf& W, const Eigen::VectorXf& b, MatVecIsa isa) {
  PackedMatVec m;
  m.isa = isa;
  m.N = static_cast<int>(W.rows()), m.K = static_cast<int>(W.cols());
  m.by_rows = m.N < kNarrow;
  m.block = isa == MatVecIsa::avx2 ? 64 : 128;  // 8 vector registers of accumulators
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
  if (isa == MatVecIsa::avx512) return avx512(*this, x, y);
  if (isa == MatVecIsa::avx2) return avx2(*this, x, y);
#endif
  portable(*this, x, y);
}

}  // namespace agv::onnx_rt
