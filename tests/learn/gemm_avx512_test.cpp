// The learner's AVX-512 products against a plain triple loop: every
// transpose, sizes on and off the kernel's 16 x 8 blocks (and odd depths,
// for bfloat16's pairs), accumulating onto what C holds, operands with
// leading dimensions beyond their rows.
#include "learn/gemm_avx512.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

namespace agv::learn {
namespace {

// x rounded to bfloat16 (to nearest, ties to even), back as a float.
float bf16(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  u = (u + 0x7FFFu + ((u >> 16) & 1u)) & 0xFFFF0000u;
  std::memcpy(&x, &u, sizeof u);
  return x;
}

using Product = void (*)(bool, bool, int, int, int, const float*, int, const float*, int, float*, int);

// Runs `product` on every shape and transpose; compares with the triple
// loop over operands passed through `round`. Returns the largest difference
// from the unrounded triple loop (what rounding the operands changed).
float compare(Product product, float (*round)(float)) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const int sizes[][3] = {{1, 1, 1}, {16, 8, 1}, {17, 9, 3}, {4, 256, 128}, {128, 256, 52}, {56, 256, 128}, {128, 56, 256}, {33, 15, 7}, {20, 40, 33}};
  int compared = 0;
  float rounding = 0.0f;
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
      std::vector<float> want = c, exact = c;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < m; ++i) {
          double sum = 0.0, unrounded = 0.0;
          for (int p = 0; p < k; ++p) {
            const float x = ta ? a[p + static_cast<std::size_t>(i) * lda] : a[i + static_cast<std::size_t>(p) * lda];
            const float y = tb ? b[j + static_cast<std::size_t>(p) * ldb] : b[p + static_cast<std::size_t>(j) * ldb];
            sum += static_cast<double>(round(x)) * round(y);
            unrounded += static_cast<double>(x) * y;
          }
          want[i + static_cast<std::size_t>(j) * ldc] += static_cast<float>(sum);
          exact[i + static_cast<std::size_t>(j) * ldc] += static_cast<float>(unrounded);
        }
      product(ta, tb, m, n, k, a.data(), lda, b.data(), ldb, c.data(), ldc);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < ldc; ++i) {
          const std::size_t at = i + static_cast<std::size_t>(j) * ldc;
          // The padding row (i == m) is not C's: it must keep its value.
          EXPECT_NEAR(c[at], want[at], 1e-4f * (1.0f + std::sqrt(static_cast<float>(k))))
              << "m " << m << " n " << n << " k " << k << " ta " << ta << " tb " << tb << " at (" << i << ", " << j << ")";
          if (::testing::Test::HasFailure()) return rounding;
          rounding = std::max(rounding, std::abs(c[at] - exact[at]));
          ++compared;
        }
    }
  }
  EXPECT_GT(compared, 100000);
  return rounding;
}

TEST(GemmAvx512, EqualsTheTripleLoopForEveryTransposeAndEdge) {
  if (!gemm_avx512_available()) GTEST_SKIP() << "this CPU has no AVX-512F: the learner uses OpenBLAS here";
  compare(gemm_avx512, [](float x) { return x; });
}

TEST(GemmAvx512, Bf16EqualsTheTripleLoopOverOperandsRoundedToBf16) {
  if (!gemm_avx512_bf16_available()) GTEST_SKIP() << "this CPU has no AVX512_BF16: products: bf16 runs the fp32 kernels here";
  const float rounding = compare(gemm_avx512_bf16, bf16);
  // The operands were rounded (8 bits of mantissa: sums over k = 256 of
  // products of numbers below 1 move by about 1e-2), not kept in fp32.
  EXPECT_GT(rounding, 1e-3f);
  EXPECT_LT(rounding, 0.2f);
}

}  // namespace
}  // namespace agv::learn
