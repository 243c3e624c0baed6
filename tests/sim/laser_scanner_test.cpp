#include "sim/laser_scanner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace agv::sim {
namespace {

LaserConfig three_beams() {
  LaserConfig c;
  c.angle_min = -M_PI / 2;
  c.angle_max = M_PI / 2;
  c.beams = 3;
  return c;
}

TEST(LaserScanner, ExactRangesToCircleAndWalls) {
  const LaserScanner scanner(three_beams(), 0.0);
  const Circle circles[] = {{{5.3, 0.0}, 1.0}};
  const Segment walls[] = {{{-5, 1}, {20, 1}}, {{-5, -1.5}, {20, -1.5}}};
  std::vector<float> out(3);
  scanner.scan({0, 0, 0}, circles, walls, nullptr, out);
  EXPECT_FLOAT_EQ(out[0], 1.5f);  // right: wall at y = -1.5
  EXPECT_FLOAT_EQ(out[1], 4.0f);  // ahead: from the mount (0.3, 0) to x = 4.3
  EXPECT_FLOAT_EQ(out[2], 1.0f);  // left: wall at y = 1
}

TEST(LaserScanner, NoReturnIsInfinityAndPoseIsApplied) {
  const LaserScanner scanner(three_beams(), 0.0);
  std::vector<float> out(3);
  scanner.scan({0, 0, 0}, {}, {}, nullptr, out);
  for (float r : out) EXPECT_TRUE(std::isinf(r));
  // Facing +y from (1, 0): the mount is at (1, 0.3), the circle 2 m ahead of it.
  const Circle circles[] = {{{1.0, 2.8}, 0.5}};
  scanner.scan({1, 0, M_PI / 2}, circles, {}, nullptr, out);
  EXPECT_NEAR(out[1], 2.0f, 1e-6);
}

// The per-shape beam window is an optimization: it must never miss a hit
// that testing every beam finds.
TEST(LaserScanner, BeamWindowMatchesTestingEveryBeam) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-4, 4), ur(0.1, 0.8), ut(-M_PI, M_PI);
  const LaserConfig cfg;  // 360 beams over 240 degrees
  const LaserScanner scanner(cfg, 0.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Circle> circles;
    for (int i = 0; i < 4; ++i) circles.push_back({{u(gen), u(gen)}, ur(gen)});
    std::vector<Segment> segments;
    for (int i = 0; i < 3; ++i) segments.push_back({{u(gen), u(gen)}, {u(gen), u(gen)}});
    const Pose2 pose{u(gen) * 0.2, u(gen) * 0.2, ut(gen)};
    std::vector<float> out(cfg.beams);
    scanner.scan(pose, circles, segments, nullptr, out);
    const Vec2 origin = to_world(pose, cfg.mount);
    for (int b = 0; b < cfg.beams; ++b) {
      const double a = pose.theta + cfg.angle(b);
      double best = cfg.range_max;
      const Vec2 d{std::cos(a), std::sin(a)};
      for (const Circle& c : circles)
        if (auto t = ray_circle(origin, d, c)) best = std::min(best, *t);
      for (const Segment& s : segments)
        if (auto t = ray_segment(origin, d, s)) best = std::min(best, *t);
      const float expect = best >= cfg.range_max ? std::numeric_limits<float>::infinity()
                                                 : static_cast<float>(std::max(best, cfg.range_min));
      if (std::isinf(expect)) ASSERT_TRUE(std::isinf(out[b])) << "trial " << trial << " beam " << b;
      else ASSERT_NEAR(out[b], expect, 1e-4) << "trial " << trial << " beam " << b;
    }
  }
}

TEST(LaserScanner, NoiseIsSeededAndBounded) {
  const LaserScanner scanner(three_beams(), 0.05);
  const Segment walls[] = {{{2, -10}, {2, 10}}};
  std::vector<float> a(3), b(3), clean(3);
  Rng r1(9), r2(9);
  scanner.scan({0, 0, 0}, {}, walls, &r1, a);
  scanner.scan({0, 0, 0}, {}, walls, &r2, b);
  scanner.scan({0, 0, 0}, {}, walls, nullptr, clean);
  EXPECT_EQ(a, b);
  EXPECT_NE(a[1], clean[1]);
  EXPECT_LE(std::abs(a[1] - clean[1]), 0.05 * 3.47);
}

TEST(Rng, FastNormalHasUnitVariance) {
  Rng rng(1);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.fast_normal();
    sum += x, sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
}

}  // namespace
}  // namespace agv::sim
