#include "sim/path_smoother.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/scenario.hpp"

namespace agv::sim {
namespace {

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

double max_deviation(std::span<const Vec2> a, std::span<const Vec2> b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, norm(a[i] - b[i]));
  return m;
}

TEST(PathSmoother, RoundsACornerAndStaysClose) {
  // A right-angle corner: curvature is a spike there before smoothing.
  auto dense = densify_path({Vec2{0, 0}, Vec2{5, 0}, Vec2{5, 5}}, 0.05);
  ASSERT_TRUE(dense.ok());
  auto smooth = smooth_path(*dense);
  ASSERT_TRUE(smooth.ok()) << smooth.status().to_string();
  ASSERT_EQ(smooth->size(), dense->size());
  const double before = max_abs(discrete_curvature(*dense));
  const double after = max_abs(discrete_curvature(*smooth));
  EXPECT_GT(before, 20.0);
  EXPECT_LT(after, 0.25 * before);  // curvature reduced
  EXPECT_LT(max_deviation(*dense, *smooth), 0.15);  // points within tolerance
  // End points pinned.
  EXPECT_LT(norm(smooth->front() - dense->front()), 1e-4);
  EXPECT_LT(norm(smooth->back() - dense->back()), 1e-4);
}

TEST(PathSmoother, LeavesAStraightLineAndATangentArcNearlyUnchanged) {
  auto line = densify_path({Vec2{0, 0}, Vec2{10, 0}}, 0.05);
  auto s = smooth_path(*line);
  ASSERT_TRUE(s.ok());
  EXPECT_LT(max_deviation(*line, *s), 1e-9);
  auto turn = densify_path({Vec2{0, 0}, Vec2{3.5, 0}, PathArc{2.0, 90}, Vec2{5.5, 6}}, 0.05);
  auto t = smooth_path(*turn);
  ASSERT_TRUE(t.ok());
  EXPECT_LT(max_deviation(*turn, *t), 0.02);
  EXPECT_LE(max_abs(discrete_curvature(*t)), 0.5 * 1.05);  // at most a slight overshoot of the arc's 1/R
}

TEST(PathSmoother, LargerLambdaSmoothsMore) {
  auto dense = densify_path({Vec2{0, 0}, Vec2{3, 0}, Vec2{3, 3}}, 0.05);
  auto weak = smooth_path(*dense, {0.1, 1e6});
  auto strong = smooth_path(*dense, {0.5, 1e6});
  ASSERT_TRUE(weak.ok() && strong.ok());
  EXPECT_LT(max_abs(discrete_curvature(*strong)), max_abs(discrete_curvature(*weak)));
  EXPECT_FALSE(smooth_path(*dense, {-1.0, 1e6}).ok());
}

}  // namespace
}  // namespace agv::sim
