#include "learn/gemm_avx512.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace agv::learn {

#if defined(__x86_64__)
namespace {

// op(A) is packed in blocks of 16 rows (one 512-bit vector), each block k
// columns of 16 floats, and a transposed B in blocks of 8 columns, each k
// rows of 8 floats: the kernel then reads them in order, one cache line
// after another. Rows and columns past m and n are packed as zeros, so the
// kernel never branches on the edges until it stores. Each copy runs along
// the source's contiguous direction.
constexpr int kRows = 16;
constexpr int kCols = 8;

// Packs a Width x k panel whose element (r, p) is at src[r * r_step +
// p * p_step] into dst[p * Width + r], zeros past `rows`. (Fixed widths: a
// full column is one vector move, not a call to memmove.)
template <int Width>
void pack_panel(const float* src, std::size_t r_step, std::size_t p_step, int rows, int k, float* dst) {
  if (rows < Width) std::fill(dst, dst + static_cast<std::size_t>(Width) * k, 0.0f);
  if (r_step == 1 && rows == Width) {  // whole columns, contiguous
    for (int p = 0; p < k; ++p) {
      const float* from = src + p * p_step;
      float* to = dst + static_cast<std::size_t>(p) * Width;
      for (int r = 0; r < Width; ++r) to[r] = from[r];
    }
  } else if (r_step == 1) {
    for (int p = 0; p < k; ++p)
      for (int r = 0; r < rows; ++r) dst[static_cast<std::size_t>(p) * Width + r] = src[p * p_step + r];
  } else {  // each row r is contiguous along p
    for (int r = 0; r < rows; ++r) {
      const float* from = src + r * r_step;
      for (int p = 0; p < k; ++p) dst[static_cast<std::size_t>(p) * Width + r] = from[p * p_step];
    }
  }
}

// op(B)'s k x 8 block as the kernel reads it: element (p, j) at
// data[p * p_step + j * j_step]. Packed, j_step is 1 and p_step 8; B stored
// as it is (column-major, not transposed), p_step is 1 and j_step its
// leading dimension, and columns past n repeat the last (in bounds; their
// sums are dropped).
// (In bfloat16 the elements are pairs along k, one 32-bit word each.)
template <typename T>
struct BBlock {
  const T* data;
  std::size_t p_step, j_step;
};

template <typename T>
void column_pointers(const BBlock<T>& b, int cols, const T* (&column)[kCols]) {
  for (int j = 0; j < kCols; ++j) column[j] = b.data + static_cast<std::size_t>(std::min(j, cols - 1)) * b.j_step;
}

// The mask of a vector's first n lanes (all 16 from n = 16 on, none below 1).
inline __mmask16 first(int n) { return n >= 16 ? static_cast<__mmask16>(0xFFFF) : static_cast<__mmask16>((1u << std::max(n, 0)) - 1u); }

// A kernel's 8 x V fp32 sums, zeroed.
template <int V>
__attribute__((target("avx512f"))) inline void zero_sums(__m512 (&acc)[kCols][V]) {
  for (int j = 0; j < kCols; ++j)
    for (int v = 0; v < V; ++v) acc[j][v] = _mm512_setzero_ps();
}

// C[0..rows, 0..cols] += the kernel's sums.
template <int V>
__attribute__((target("avx512f"))) inline void add_sums(__m512 (&acc)[kCols][V], float* c, std::size_t ldc, int rows, int cols) {
  for (int v = 0; v < V; ++v) {
    const __mmask16 mask = first(rows - v * kRows);
    for (int j = 0; j < cols; ++j) {
      float* col = c + static_cast<std::size_t>(j) * ldc + v * kRows;
      _mm512_mask_storeu_ps(col, mask, _mm512_add_ps(_mm512_maskz_loadu_ps(mask, col), acc[j][v]));
    }
  }
}

// C[0..rows, 0..cols] += (V row blocks of packed A) x (one k x 8 block of
// B): 8 x V accumulators, each k step V loads, 8 broadcasts and 8 V FMAs, so
// the FMA units, not the loads, set the pace.
template <int V>
__attribute__((target("avx512f"))) void kernel(int k, const float* a, std::size_t a_block, BBlock<float> b, float* c, std::size_t ldc,
                                               int rows, int cols) {
  const float* column[kCols];
  column_pointers(b, cols, column);
  __m512 acc[kCols][V];
  zero_sums<V>(acc);
  for (int p = 0; p < k; ++p) {
    __m512 av[V];
    for (int v = 0; v < V; ++v) av[v] = _mm512_loadu_ps(a + v * a_block + static_cast<std::size_t>(p) * kRows);
    const std::size_t at = static_cast<std::size_t>(p) * b.p_step;
    for (int j = 0; j < kCols; ++j) {
      const __m512 bj = _mm512_set1_ps(column[j][at]);
      for (int v = 0; v < V; ++v) acc[j][v] = _mm512_fmadd_ps(av[v], bj, acc[j][v]);
    }
  }
  add_sums<V>(acc, c, ldc, rows, cols);
}

// bfloat16 products (AVX512_BF16): each 32-bit lane holds a pair of bf16
// along k, low half first, and VDPBF16PS adds both of a lane's products to
// its fp32 sum, so one instruction does the work of two FMAs. Rounding to
// bf16 is the hardware's (to nearest even, NaN kept NaN).
#define AGV_BF16 __attribute__((target("avx512f,avx512bw,avx512vl,avx512bf16")))

// 16 (8) floats, those past `mask` read as 0, as bf16 in the low halves of
// 32-bit lanes. (The zero-masked forms: GCC 12 warns of the plain forms' own
// undefined vectors.)
AGV_BF16 inline __m512i bf16_lanes(const float* p, __mmask16 mask) {
  return _mm512_maskz_cvtepu16_epi32(0xFFFF, reinterpret_cast<__m256i>(_mm512_cvtneps_pbh(_mm512_maskz_loadu_ps(mask, p))));
}
AGV_BF16 inline __m256i bf16_lanes8(const float* p, __mmask8 mask) {
  return _mm256_maskz_cvtepu16_epi32(0xFF, reinterpret_cast<__m128i>(_mm256_cvtneps_pbh(_mm256_maskz_loadu_ps(mask, p))));
}

// 32 consecutive floats (those from `left` on read as 0) as 16 pairs.
AGV_BF16 inline __m512i bf16_pairs(const float* p, int left) {
  return reinterpret_cast<__m512i>(
      _mm512_cvtne2ps_pbh(_mm512_maskz_loadu_ps(first(left - 16), p + 16), _mm512_maskz_loadu_ps(first(left), p)));
}

// A's panel of kRows rows as pairs: dst[q * kRows + r] = (A(r, 2q), A(r, 2q + 1)),
// element (r, p) at src[r * r_step + p * p_step]; zeros past `rows` and k.
AGV_BF16 void pack_a_pairs(const float* src, std::size_t r_step, std::size_t p_step, int rows, int k, std::uint32_t* dst) {
  const int pairs = (k + 1) / 2;
  if (r_step == 1) {  // a column of the panel is contiguous
    for (int q = 0; q < pairs; ++q) {
      const float* even = src + 2 * q * p_step;
      __m512i w = bf16_lanes(even, first(rows));
      if (2 * q + 1 < k) w = _mm512_or_si512(w, _mm512_maskz_slli_epi32(0xFFFF, bf16_lanes(even + p_step, first(rows)), 16));
      _mm512_storeu_si512(dst + static_cast<std::size_t>(q) * kRows, w);
    }
    return;
  }
  // Each row is contiguous along k (p_step 1): 32 of its floats are 16
  // pairs, which land kRows words apart.
  if (rows < kRows) std::fill(dst, dst + static_cast<std::size_t>(kRows) * pairs, 0u);
  const __m512i apart = _mm512_mullo_epi32(_mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0), _mm512_set1_epi32(kRows));
  for (int r = 0; r < rows; ++r)
    for (int p = 0; p < k; p += 32)
      _mm512_mask_i32scatter_epi32(dst + static_cast<std::size_t>(p / 2) * kRows + r, first((k - p + 1) / 2), apart,
                                   bf16_pairs(src + r * r_step + p, k - p), 4);
}

// A transposed B's panel of kCols columns as pairs: dst[q * kCols + j] =
// (B(2q, j), B(2q + 1, j)), element (p, j) at src[j + p * p_step]; zeros past `cols` and k.
AGV_BF16 void pack_b_pairs(const float* src, std::size_t p_step, int cols, int k, std::uint32_t* dst) {
  const __mmask8 mask = static_cast<__mmask8>(first(std::min(cols, kCols)));
  for (int q = 0; q < (k + 1) / 2; ++q) {
    const float* even = src + 2 * q * p_step;
    __m256i w = bf16_lanes8(even, mask);
    if (2 * q + 1 < k) w = _mm256_or_si256(w, _mm256_maskz_slli_epi32(0xFF, bf16_lanes8(even + p_step, mask), 16));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + static_cast<std::size_t>(q) * kCols), w);
  }
}

// B stored as it is (each column contiguous along k) as pairs, column after
// column: dst[j * pairs + q] = (B(2q, j), B(2q + 1, j)).
AGV_BF16 void pair_columns(const float* src, std::size_t ld, int n, int k, std::uint32_t* dst) {
  const int pairs = (k + 1) / 2;
  for (int j = 0; j < n; ++j)
    for (int p = 0; p < k; p += 32)
      _mm512_mask_storeu_epi32(dst + static_cast<std::size_t>(j) * pairs + p / 2, first((k - p + 1) / 2), bf16_pairs(src + j * ld + p, k - p));
}

// kernel<V> in bf16: each step a pair of k.
template <int V>
AGV_BF16 void kernel_bf16(int pairs, const std::uint32_t* a, std::size_t a_block, BBlock<std::uint32_t> b, float* c, std::size_t ldc,
                          int rows, int cols) {
  const std::uint32_t* column[kCols];
  column_pointers(b, cols, column);
  __m512 acc[kCols][V];
  zero_sums<V>(acc);
  for (int q = 0; q < pairs; ++q) {
    __m512bh av[V];
    for (int v = 0; v < V; ++v) av[v] = reinterpret_cast<__m512bh>(_mm512_loadu_si512(a + v * a_block + static_cast<std::size_t>(q) * kRows));
    const std::size_t at = static_cast<std::size_t>(q) * b.p_step;
    for (int j = 0; j < kCols; ++j) {
      const __m512bh bj = reinterpret_cast<__m512bh>(_mm512_set1_epi32(static_cast<int>(column[j][at])));
      for (int v = 0; v < V; ++v) acc[j][v] = _mm512_dpbf16_ps(acc[j][v], av[v], bj);
    }
  }
  add_sums<V>(acc, c, ldc, rows, cols);
}
#undef AGV_BF16

// What differs between the two precisions: the packed element, the depth
// the kernel steps over, how A and B are packed, the kernel.
struct Fp32 {
  using T = float;
  static int depth(int k) { return k; }
  static void pack_a(const float* src, std::size_t r_step, std::size_t p_step, int rows, int k, float* dst) {
    pack_panel<kRows>(src, r_step, p_step, rows, k, dst);
  }
  static void pack_b(const float* src, std::size_t p_step, int cols, int k, float* dst) { pack_panel<kCols>(src, 1, p_step, cols, k, dst); }
  // B stored as it is is read where it is: each of its columns is contiguous
  // along k, and copying it would cost a quarter of the products (each of
  // its elements meets only m / 16 vectors of A).
  static BBlock<float> columns(const float* b, std::size_t ld, int, int, std::vector<float>&) { return {b, 1, ld}; }
  template <int V>
  static void run(int k, const float* a, std::size_t a_block, BBlock<float> b, float* c, std::size_t ldc, int rows, int cols) {
    kernel<V>(k, a, a_block, b, c, ldc, rows, cols);
  }
};

struct Bf16 {
  using T = std::uint32_t;
  static int depth(int k) { return (k + 1) / 2; }
  static void pack_a(const float* src, std::size_t r_step, std::size_t p_step, int rows, int k, T* dst) {
    pack_a_pairs(src, r_step, p_step, rows, k, dst);
  }
  static void pack_b(const float* src, std::size_t p_step, int cols, int k, T* dst) { pack_b_pairs(src, p_step, cols, k, dst); }
  // B stored as it is must become bf16 first: its pairs are adjacent.
  static BBlock<T> columns(const float* b, std::size_t ld, int n, int k, std::vector<T>& copy) {
    const std::size_t pairs = static_cast<std::size_t>(depth(k));
    if (copy.size() < pairs * n) copy.resize(pairs * n);
    pair_columns(b, ld, n, k, copy.data());
    return {copy.data(), 1, pairs};
  }
  template <int V>
  static void run(int pairs, const T* a, std::size_t a_block, BBlock<T> b, float* c, std::size_t ldc, int rows, int cols) {
    kernel_bf16<V>(pairs, a, a_block, b, c, ldc, rows, cols);
  }
};

template <typename P>
void product(bool ta, bool tb, int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c, int ldc) {
  if (m <= 0 || n <= 0 || k <= 0) return;
  using T = typename P::T;
  thread_local std::vector<T> packed_a, packed_b;
  const int depth = P::depth(k);
  const int m_blocks = (m + kRows - 1) / kRows, n_blocks = (n + kCols - 1) / kCols;
  const std::size_t a_block = static_cast<std::size_t>(kRows) * depth, b_block = static_cast<std::size_t>(kCols) * depth;
  if (packed_a.size() < m_blocks * a_block) packed_a.resize(m_blocks * a_block);
  if (tb && packed_b.size() < n_blocks * b_block) packed_b.resize(n_blocks * b_block);
  // op(A)(i, p) is a[i + p lda], or a[p + i lda] when stored transposed; op(B)(p, j) likewise.
  const std::size_t la = static_cast<std::size_t>(lda), lb = static_cast<std::size_t>(ldb);
  for (int ib = 0; ib < m_blocks; ++ib) {
    const int i0 = ib * kRows;
    P::pack_a(a + (ta ? i0 * la : i0), ta ? la : 1, ta ? 1 : la, std::min(kRows, m - i0), k, packed_a.data() + ib * a_block);
  }
  // A transposed B is packed (8 contiguous elements a row).
  if (tb)
    for (int jb = 0; jb < n_blocks; ++jb) {
      const int j0 = jb * kCols;
      P::pack_b(b + j0, lb, std::min(kCols, n - j0), k, packed_b.data() + jb * b_block);
    }
  const BBlock<T> in_place = tb ? BBlock<T>{} : P::columns(b, lb, n, k, packed_b);
  // One column block of B (8 k elements, in L1) against every row block of
  // A (from L2: 64 KB for 128 x 128 in fp32), two row blocks at a time.
  for (int jb = 0; jb < n_blocks; ++jb) {
    const BBlock<T> bp = tb ? BBlock<T>{packed_b.data() + jb * b_block, kCols, 1}
                            : BBlock<T>{in_place.data + jb * kCols * in_place.j_step, in_place.p_step, in_place.j_step};
    const int cols = std::min(kCols, n - jb * kCols);
    float* c_cols = c + static_cast<std::size_t>(jb) * kCols * ldc;
    int ib = 0;
    for (; ib + 1 < m_blocks; ib += 2)
      P::template run<2>(depth, packed_a.data() + ib * a_block, a_block, bp, c_cols + ib * kRows, ldc, std::min(2 * kRows, m - ib * kRows), cols);
    if (ib < m_blocks) P::template run<1>(depth, packed_a.data() + ib * a_block, a_block, bp, c_cols + ib * kRows, ldc, m - ib * kRows, cols);
  }
}

}  // namespace

bool gemm_avx512_available() {
  static const bool available = __builtin_cpu_supports("avx512f");
  return available;
}

bool gemm_avx512_bf16_available() {
  static const bool available = gemm_avx512_available() && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl") &&
                                __builtin_cpu_supports("avx512bf16");
  return available;
}

void gemm_avx512(bool ta, bool tb, int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c, int ldc) {
  product<Fp32>(ta, tb, m, n, k, a, lda, b, ldb, c, ldc);
}

void gemm_avx512_bf16(bool ta, bool tb, int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c, int ldc) {
  product<Bf16>(ta, tb, m, n, k, a, lda, b, ldb, c, ldc);
}

#else
bool gemm_avx512_available() { return false; }
bool gemm_avx512_bf16_available() { return false; }
void gemm_avx512(bool, bool, int, int, int, const float*, int, const float*, int, float*, int) {}
void gemm_avx512_bf16(bool, bool, int, int, int, const float*, int, const float*, int, float*, int) {}
#endif

}  // namespace agv::learn
