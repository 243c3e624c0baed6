#include "agv/geometry.hpp"

#include <gtest/gtest.h>

namespace agv {
namespace {

TEST(RayCircle, HitsTheNearSideOfTheCircle) {
  const auto t = ray_circle({0, 0}, {1, 0}, {{5, 0}, 1});
  ASSERT_TRUE(t);
  EXPECT_DOUBLE_EQ(*t, 4.0);
}

TEST(RayCircle, OffsetHitFollowsPythagoras) {
  // Circle at (5, 0.6), r = 1: the ray y = 0 enters at x = 5 - sqrt(1 - 0.36) = 4.2.
  const auto t = ray_circle({0, 0}, {1, 0}, {{5, 0.6}, 1});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 4.2, 1e-12);
}

TEST(RayCircle, MissesBehindAndBeside) {
  EXPECT_FALSE(ray_circle({0, 0}, {1, 0}, {{-5, 0}, 1}));
  EXPECT_FALSE(ray_circle({0, 0}, {1, 0}, {{5, 1.01}, 1}));
}

TEST(RayCircle, StartingInsideHitsAtZero) {
  const auto t = ray_circle({0, 0}, {1, 0}, {{0.2, 0}, 1});
  ASSERT_TRUE(t);
  EXPECT_EQ(*t, 0.0);
}

TEST(RaySegment, HitsAndMisses) {
  const Segment wall{{3, -1}, {3, 1}};
  ASSERT_TRUE(ray_segment({0, 0}, {1, 0}, wall));
  EXPECT_DOUBLE_EQ(*ray_segment({0, 0}, {1, 0}, wall), 3.0);
  // 45 degrees up: hits the wall at y = 3, beyond its end.
  EXPECT_FALSE(ray_segment({0, 0}, {std::sqrt(0.5), std::sqrt(0.5)}, wall));
  EXPECT_FALSE(ray_segment({0, 0}, {-1, 0}, wall));                // behind
  EXPECT_FALSE(ray_segment({0, 0}, {1, 0}, {{1, 1}, {5, 1}}));      // parallel
}

TEST(ClipSegmentToBox, ReturnsTheInsideInterval) {
  const Box box{0, 1, -1, 1};
  const auto clip = clip_segment_to_box({-1, 0}, {3, 0}, box);
  ASSERT_TRUE(clip);
  EXPECT_DOUBLE_EQ(clip->t0, 0.25);
  EXPECT_DOUBLE_EQ(clip->t1, 0.5);
  EXPECT_FALSE(clip_segment_to_box({-1, 2}, {3, 2}, box));
  EXPECT_FALSE(clip_segment_to_box({2, -3}, {2, 3}, box));
  const auto inside = clip_segment_to_box({0.2, 0.1}, {0.4, 0.3}, box);
  ASSERT_TRUE(inside);
  EXPECT_EQ(inside->t0, 0.0);
  EXPECT_EQ(inside->t1, 1.0);
}

TEST(CircleOverlapsBox, CornerContactIsExact) {
  const Box box{-1, 1, -1, 1};
  // Centre (1.75, 2) is exactly 1.25 from the corner (1, 1).
  EXPECT_TRUE(circle_overlaps_box({{1.75, 2.0}, 1.25}, box));
  EXPECT_FALSE(circle_overlaps_box({{1.75, 2.0}, 1.249}, box));
  EXPECT_TRUE(circle_overlaps_box({{0, 0}, 0.1}, box));  // inside
  EXPECT_TRUE(circle_overlaps_box({{1.5, 0}, 0.5}, box));
  EXPECT_FALSE(circle_overlaps_box({{1.5, 0}, 0.49}, box));
}

TEST(DistanceToSegment, ClampsToTheEnds) {
  const Segment s{{0, 0}, {2, 0}};
  EXPECT_DOUBLE_EQ(distance_to_segment({1, 1}, s), 1.0);
  EXPECT_DOUBLE_EQ(distance_to_segment({3, 0}, s), 1.0);
  EXPECT_DOUBLE_EQ(distance_to_segment({-3, 4}, s), 5.0);
}

}  // namespace
}  // namespace agv
