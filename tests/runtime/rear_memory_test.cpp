#include "agv/rear_memory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "agv/testing/alloc_counter.hpp"

namespace agv {
namespace {

const Box kBody{-0.3, 0.3, -0.25, 0.25};
const float kNone = std::numeric_limits<float>::quiet_NaN();

// Drives straight along x from x0 to x1 at 0.05 m a decision (0.1 s), with no returns.
double drive(RearMemory& m, double x0, double x1, double t0) {
  const std::vector<float> none(4, kNone);
  double t = t0;
  for (double x = x0; x <= x1 + 1e-9; x += 0.05, t += 0.1) m.record({x, 0.0, 0.0}, none, none, t);
  return t - 0.1;
}

TEST(RearMemory, TheAgvMayBackOverTheGroundItCameOver) {
  RearMemory m(RearMemoryConfig{}, 4);
  const double t = drive(m, 0.0, 2.0, 10.0);
  const Pose2 here{2.0, 0.0, 0.0};
  EXPECT_TRUE(m.came_along(here, {-0.3, 0.0}, {-1.5, 0.0}, kBody, t)) << "1.5 m of its 2 m trail";
  EXPECT_FALSE(m.came_along(here, {-0.3, 0.0}, {-2.6, 0.0}, kBody, t)) << "beyond where it started (its body reached -0.3)";
  EXPECT_FALSE(m.came_along(here, {-0.3, 0.6}, {-1.5, 0.6}, kBody, t)) << "beside its trail";
  EXPECT_TRUE(m.came_along(here, {-0.3, 0.0}, {-1.5, 0.0}, kBody, t + 20.0)) << "after waiting 20 s at a shut gap it still knows the way back";
  EXPECT_FALSE(m.came_along(here, {-0.3, 0.0}, {-1.5, 0.0}, kBody, t + 31.0)) << "forgotten after keep_for";
  // Facing the other way, "behind" is where it has not been.
  EXPECT_FALSE(m.came_along({2.0, 0.0, M_PI}, {-0.3, 0.0}, {-1.0, 0.0}, kBody, t));
}

TEST(RearMemory, ReturnsAreRememberedInTheWorldFrame) {
  RearMemory m(RearMemoryConfig{}, 2);
  // At x = 0 a post 1 m ahead (body frame), then drive 1.5 m on.
  const std::vector<float> xs{1.0f, kNone}, ys{0.0f, kNone};
  m.record({0.0, 0.0, 0.0}, xs, ys, 0.0);
  const double t = drive(m, 0.05, 1.5, 0.1);
  const Pose2 here{1.5, 0.0, 0.0};
  std::vector<Vec2> out(m.capacity());
  const Box behind{-1.0, 0.0, -0.5, 0.5};
  ASSERT_EQ(m.returns_in(here, behind, t, out), 1u) << "seen once (the other beam saw nothing)";
  EXPECT_NEAR(out[0].x, -0.5, 1e-9) << "the post is now 0.5 m behind";
  EXPECT_NEAR(out[0].y, 0.0, 1e-9);
  EXPECT_EQ(m.returns_in(here, {-0.4, 0.0, -0.5, 0.5}, t, out), 0u) << "not within 0.4 m behind";
  ASSERT_EQ(m.returns_in({1.5, 0.0, M_PI / 2}, {-0.1, 0.1, 0.0, 1.0}, t, out), 1u);
  EXPECT_NEAR(out[0].y, 0.5, 1e-9) << "in the frame of the pose asked about: facing +y, the post (at -x) is on its left";
  EXPECT_EQ(m.returns_in(here, behind, t + 31.0, out), 0u) << "forgotten after keep_for";
  EXPECT_EQ(m.returns_in(here, behind, t, std::span(out).first(0)), 0u) << "no more than fit";
  // Returns beyond `reach` are not kept.
  RearMemory near(RearMemoryConfig{.reach = 0.5}, 2);
  near.record({0.0, 0.0, 0.0}, xs, ys, 0.0);
  EXPECT_EQ(near.returns_in({0.0, 0.0, 0.0}, {-2.0, 2.0, -2.0, 2.0}, 0.0, out), 0u);
}

// The trail behind a pose: where o was `reach` back along the way it came,
// round a bend too.
TEST(RearMemory, TheTrailBehindFollowsTheWayItCame) {
  RearMemory m(RearMemoryConfig{}, 1);
  const std::vector<float> none(1, kNone);
  // A quarter circle of radius 1 m to the left, from (0, -1) heading +x to (1, 0) heading +y.
  double t = 0.0;
  Pose2 pose;
  for (int i = 0; i <= 40; ++i, t += 0.1) {
    const double a = M_PI / 2 * i / 40;
    pose = {std::sin(a), -std::cos(a), a};
    m.record(pose, none, none, t);
  }
  t -= 0.1;
  const auto p = m.trail_behind(pose, 0.5, t);
  ASSERT_TRUE(p.has_value());
  EXPECT_LT(p->x, 0.0);
  EXPECT_NEAR(std::hypot(p->x, p->y), 0.5, 0.05) << "the newest pose at least 0.5 m back";
  EXPECT_NEAR(2.0 * p->y / (p->x * p->x + p->y * p->y), 1.0, 0.05) << "on the circle it came along (curvature 1/m)";
  EXPECT_FALSE(m.trail_behind(pose, 2.0, t).has_value()) << "longer than the trail";
  EXPECT_FALSE(m.trail_behind({pose.x, pose.y, pose.theta + M_PI}, 0.5, t).has_value()) << "turned round: the trail lies ahead";
  EXPECT_FALSE(m.trail_behind(pose, 0.5, t + 31.0).has_value()) << "forgotten after keep_for";
}

TEST(RearMemory, RecordsWithoutAllocating) {
  RearMemory m(RearMemoryConfig{}, 360);
  std::vector<float> xs(360, 0.5f), ys(360, 0.1f);
  const std::size_t before = testing::allocations();
  for (int i = 0; i < 1000; ++i) m.record({0.05 * i, 0.0, 0.0}, xs, ys, 0.1 * i);  // far more than the rings hold
  EXPECT_EQ(testing::allocations() - before, 0u);
  // A full trail ring has forgotten the oldest poses, not the newest.
  EXPECT_TRUE(m.came_along({49.95, 0.0, 0.0}, {-0.3, 0.0}, {-1.0, 0.0}, kBody, 99.9));
}

}  // namespace
}  // namespace agv
