#include "agv/tentacles.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace agv {
namespace {

TEST(Tentacles, RadiiOfEquation2ForFifteen) {
  const TentacleFamily fam{0.5, 1.5, 15};
  ASSERT_TRUE(fam.validate().ok());
  // Left side: rho^k R_min for k = 0..6.
  for (int k = 0; k <= 6; ++k) EXPECT_NEAR(fam.radius(k), std::pow(1.5, k) * 0.5, 1e-12) << k;
  EXPECT_DOUBLE_EQ(fam.radius(0), 0.5);
  EXPECT_DOUBLE_EQ(fam.radius(1), 0.75);
  EXPECT_NEAR(fam.radius(6), 5.6953125, 1e-12);
  // k = 7 is straight.
  EXPECT_TRUE(std::isinf(fam.radius(7)));
  EXPECT_EQ(fam.curvature(7), 0.0);
  // Right side mirrors the left: r_k = -rho^(n-1-k) R_min (the printed k-7 is for n = 15).
  for (int k = 8; k <= 14; ++k) EXPECT_NEAR(fam.radius(k), -fam.radius(14 - k), 1e-12) << k;
  EXPECT_DOUBLE_EQ(fam.radius(14), -0.5);
  EXPECT_NEAR(fam.radius(8), -5.6953125, 1e-12);
}

TEST(Tentacles, CurvatureIsStrictlyDecreasing) {
  for (int n : {3, 7, 15, 21}) {
    const TentacleFamily fam{0.6, 1.7, n};
    for (int k = 1; k < n; ++k) EXPECT_LT(fam.curvature(k), fam.curvature(k - 1)) << "n=" << n << " k=" << k;
    EXPECT_EQ(fam.middle(), (n - 1) / 2);
  }
}

TEST(Tentacles, ValidateRejectsBadFamilies) {
  EXPECT_FALSE((TentacleFamily{0.5, 1.5, 14}).validate().ok());
  EXPECT_FALSE((TentacleFamily{0.5, 1.5, 1}).validate().ok());
  EXPECT_FALSE((TentacleFamily{0.0, 1.5, 15}).validate().ok());
  EXPECT_FALSE((TentacleFamily{0.5, 1.0, 15}).validate().ok());
  EXPECT_FALSE((TentacleFamily{NAN, 1.5, 15}).validate().ok());
  EXPECT_EQ((TentacleFamily{0.5, 1.5, 14}).validate().code(), StatusCode::invalid_argument);
}

}  // namespace
}  // namespace agv
