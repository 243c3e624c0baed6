#include "agv/action.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace agv {
namespace {

TEST(ActionDecode, MapsEachOutputToItsRange) {
  const ActionDecodeConfig cfg;
  ASSERT_TRUE(cfg.validate().ok());
  ASSERT_EQ(cfg.size(), 4);
  const float lo[] = {-1, -1, -1, -1};
  const Action a = decode_action(lo, cfg);
  EXPECT_DOUBLE_EQ(a.family.r_min, cfg.r_min_lo);
  EXPECT_DOUBLE_EQ(a.family.rho, cfg.rho_lo);
  EXPECT_EQ(a.family.n, 15);
  EXPECT_EQ(a.k, 0);
  EXPECT_FALSE(a.stop);
  EXPECT_DOUBLE_EQ(a.curvature, 1.0 / cfg.r_min_lo);  // tightest left
  EXPECT_DOUBLE_EQ(a.speed, cfg.speed);

  const float mid[] = {0, 0, 0, 0};
  const Action m = decode_action(mid, cfg);
  EXPECT_DOUBLE_EQ(m.family.r_min, 0.5 * (cfg.r_min_lo + cfg.r_min_hi));
  EXPECT_EQ(m.k, 7);
  EXPECT_EQ(m.curvature, 0.0);

  const float hi[] = {1, 1, 1, 1};
  const Action h = decode_action(hi, cfg);
  EXPECT_EQ(h.k, 14);
  EXPECT_TRUE(h.stop);
  EXPECT_EQ(h.speed, 0.0);
}

TEST(ActionDecode, ClampsOutOfRangeAndStopsOnNonFinite) {
  const ActionDecodeConfig cfg;
  const float big[] = {7, -9, 3, -5};
  const Action a = decode_action(big, cfg);
  EXPECT_DOUBLE_EQ(a.family.r_min, cfg.r_min_hi);
  EXPECT_DOUBLE_EQ(a.family.rho, cfg.rho_lo);
  EXPECT_EQ(a.k, 14);
  EXPECT_FALSE(a.stop);
  const float nan[] = {0, NAN, 0, -1};
  const Action n = decode_action(nan, cfg);
  EXPECT_TRUE(n.stop);
  EXPECT_EQ(n.speed, 0.0);
  EXPECT_EQ(n.curvature, 0.0);
}

TEST(ActionDecode, EncodeRoundTripsEveryTentacle) {
  ActionDecodeConfig cfg;
  for (const std::vector<int>& choices : {std::vector<int>{15}, std::vector<int>{9, 15, 21}}) {
    cfg.n_choices = choices;
    for (int n : choices) {
      const TentacleFamily fam{0.8, 1.6, n};
      for (int k = 0; k < n; ++k) {
        std::vector<float> out(cfg.size());
        encode_action(fam, k, k % 3 == 0, cfg, out);
        const Action a = decode_action(out, cfg);
        EXPECT_EQ(a.family.n, n);
        EXPECT_EQ(a.k, k);
        EXPECT_EQ(a.stop, k % 3 == 0);
        EXPECT_NEAR(a.family.r_min, 0.8, 1e-6);
        EXPECT_NEAR(a.family.rho, 1.6, 1e-6);
      }
    }
  }
}

TEST(ActionDecode, ValidateRejectsBadConfigs) {
  ActionDecodeConfig cfg;
  cfg.n_choices = {14};
  EXPECT_FALSE(cfg.validate().ok());
  cfg = {};
  cfg.rho_lo = 0.9;
  EXPECT_FALSE(cfg.validate().ok());
  cfg = {};
  cfg.n_choices.clear();
  EXPECT_FALSE(cfg.validate().ok());
  cfg = {};
  cfg.stop_threshold = 1.5;
  EXPECT_FALSE(cfg.validate().ok());
}

}  // namespace
}  // namespace agv
