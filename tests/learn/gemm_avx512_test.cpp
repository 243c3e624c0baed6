// The learner's AVX-512 product against a plain triple loop: every
// transpose, sizes on and off the kernel's 16 x 8 blocks, accumulating onto
// what C holds, operands with leading dimensions beyond their rows.
#include "learn/gemm_avx512.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace agv::learn {
namespace {

TEST(GemmAvx512, EqualsTheTripleLoopForEveryTransposeAndEdge) {
  if (!gemm_avx512_available()) GTEST_SKIP() << "this CPU has no AVX-512F: the learner uses OpenBLAS here";
  std::mt19937 gen(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const int sizes[][3] = {{1, 1, 1}, {16, 8, 1}, {17, 9, 3}, {4, 256, 128}, {128, 256, 52}, {56, 256, 128}, {128, 56, 256}, {33, 15, 7}};
  int compared = 0;
  for (const auto& s : sizes) {
    const int m = s[0], n = s[1], k = s[2];
    for (int t = 0; t < 4; ++t) {
      const bool ta = t & 1, tb = t & 2;
      const int lda = (ta ? k : m) + 3, ldb = (tb ? n : k) + 2, ldc = m + 1;  // padded columns
      std::vector<float> a(static_cast<std::size_t>(lda) * (ta ? m : k)), b(static_cast<std::size_t>(ldb) * (tb ? k : n));
      std::vector<float> c(static_cast<std::size_t>(ldc) * n);
      for (float& x : a) x = u(gen);
      for (float& x : b) x = u(gen);
      for (float& x : c) x = u(gen);
      std::vector<float> want = c;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < m; ++i) {
          double sum = 0.0;
          for (int p = 0; p < k; ++p) {
            const float x = ta ? a[p + static_cast<std::size_t>(i) * lda] : a[i + static_cast<std::size_t>(p) * lda];
            const float y = tb ? b[j + static_cast<std::size_t>(p) * ldb] : b[p + static_cast<std::size_t>(j) * ldb];
            sum += static_cast<double>(x) * y;
          }
          want[i + static_cast<std::size_t>(j) * ldc] += static_cast<float>(sum);
        }
      gemm_avx512(ta, tb, m, n, k, a.data(), lda, b.data(), ldb, c.data(), ldc);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < ldc; ++i) {
          const std::size_t at = i + static_cast<std::size_t>(j) * ldc;
          // The padding row (i == m) is not C's: it must keep its value.
          ASSERT_NEAR(c[at], want[at], 1e-4f * (1.0f + std::sqrt(static_cast<float>(k))))
              << "m " << m << " n " << n << " k " << k << " ta " << ta << " tb " << tb << " at (" << i << ", " << j << ")";
          ++compared;
        }
    }
  }
  EXPECT_GT(compared, 100000);
}

}  // namespace
}  // namespace agv::learn
