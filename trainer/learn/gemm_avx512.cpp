#include "learn/gemm_avx512.hpp"

#include <algorithm>
#include <cstddef>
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
struct BBlock {
  const float* data;
  std::size_t p_step, j_step;
};

// C[0..rows, 0..cols] += (V row blocks of packed A) x (one k x 8 block of
// B): 8 x V accumulators, each k step V loads, 8 broadcasts and 8 V FMAs, so
// the FMA units, not the loads, set the pace.
template <int V>
__attribute__((target("avx512f"))) void kernel(int k, const float* a, std::size_t a_block, BBlock b, float* c, std::size_t ldc, int rows,
                                               int cols) {
  const float* column[kCols];
  for (int j = 0; j < kCols; ++j) column[j] = b.data + static_cast<std::size_t>(std::min(j, cols - 1)) * b.j_step;
  __m512 acc[kCols][V];
  for (int j = 0; j < kCols; ++j)
    for (int v = 0; v < V; ++v) acc[j][v] = _mm512_setzero_ps();
  for (int p = 0; p < k; ++p) {
    __m512 av[V];
    for (int v = 0; v < V; ++v) av[v] = _mm512_loadu_ps(a + v * a_block + static_cast<std::size_t>(p) * kRows);
    const std::size_t at = static_cast<std::size_t>(p) * b.p_step;
    for (int j = 0; j < kCols; ++j) {
      const __m512 bj = _mm512_set1_ps(column[j][at]);
      for (int v = 0; v < V; ++v) acc[j][v] = _mm512_fmadd_ps(av[v], bj, acc[j][v]);
    }
  }
  for (int v = 0; v < V; ++v) {
    const int left = rows - v * kRows;
    const __mmask16 mask = left >= kRows ? static_cast<__mmask16>(0xFFFF) : static_cast<__mmask16>((1u << left) - 1u);
    for (int j = 0; j < cols; ++j) {
      float* col = c + static_cast<std::size_t>(j) * ldc + v * kRows;
      _mm512_mask_storeu_ps(col, mask, _mm512_add_ps(_mm512_maskz_loadu_ps(mask, col), acc[j][v]));
    }
  }
}

}  // namespace

bool gemm_avx512_available() {
  static const bool available = __builtin_cpu_supports("avx512f");
  return available;
}

void gemm_avx512(bool ta, bool tb, int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c, int ldc) {
  if (m <= 0 || n <= 0 || k <= 0) return;
  thread_local std::vector<float> packed_a, packed_b;
  const int m_blocks = (m + kRows - 1) / kRows, n_blocks = (n + kCols - 1) / kCols;
  const std::size_t a_block = static_cast<std::size_t>(kRows) * k, b_block = static_cast<std::size_t>(kCols) * k;
  if (packed_a.size() < m_blocks * a_block) packed_a.resize(m_blocks * a_block);
  if (tb && packed_b.size() < n_blocks * b_block) packed_b.resize(n_blocks * b_block);
  // op(A)(i, p) is a[i + p lda], or a[p + i lda] when stored transposed; op(B)(p, j) likewise.
  const std::size_t la = static_cast<std::size_t>(lda), lb = static_cast<std::size_t>(ldb);
  for (int ib = 0; ib < m_blocks; ++ib) {
    const int i0 = ib * kRows;
    pack_panel<kRows>(a + (ta ? i0 * la : i0), ta ? la : 1, ta ? 1 : la, std::min(kRows, m - i0), k, packed_a.data() + ib * a_block);
  }
  // A transposed B is packed (8 contiguous floats a row); one stored as it is
  // is read where it is: each of its columns is contiguous along k, and
  // copying it would cost a quarter of the products (each of its elements
  // meets only m / 16 vectors of A).
  if (tb)
    for (int jb = 0; jb < n_blocks; ++jb) {
      const int j0 = jb * kCols;
      pack_panel<kCols>(b + j0, 1, lb, std::min(kCols, n - j0), k, packed_b.data() + jb * b_block);
    }
  // One column block of B (8 k floats, in L1) against every row block of A
  // (from L2: 64 KB for 128 x 128), two row blocks at a time.
  for (int jb = 0; jb < n_blocks; ++jb) {
    const BBlock bp = tb ? BBlock{packed_b.data() + jb * b_block, kCols, 1} : BBlock{b + jb * kCols * lb, 1, lb};
    const int cols = std::min(kCols, n - jb * kCols);
    float* c_cols = c + static_cast<std::size_t>(jb) * kCols * ldc;
    int ib = 0;
    for (; ib + 1 < m_blocks; ib += 2)
      kernel<2>(k, packed_a.data() + ib * a_block, a_block, bp, c_cols + ib * kRows, ldc, std::min(2 * kRows, m - ib * kRows), cols);
    if (ib < m_blocks) kernel<1>(k, packed_a.data() + ib * a_block, a_block, bp, c_cols + ib * kRows, ldc, m - ib * kRows, cols);
  }
}

#else
bool gemm_avx512_available() { return false; }
void gemm_avx512(bool, bool, int, int, int, const float*, int, const float*, int, float*, int) {}
#endif

}  // namespace agv::learn
