#include "agv/global_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace agv {
namespace {

GlobalPath straight(double length = 10.0) {
  std::vector<Vec2> pts;
  for (double x = 0; x <= length + 1e-9; x += 0.05) pts.push_back({x, 0.0});
  return *GlobalPath::create(pts, 2.0);
}

TEST(GlobalPath, StraightPathCollapsesToOneSegmentWithTwoWalls) {
  const GlobalPath p = straight();
  EXPECT_EQ(p.points().size(), 2u);
  EXPECT_NEAR(p.length(), 10.0, 1e-9);
  ASSERT_EQ(p.edges().size(), 2u);
  EXPECT_NEAR(p.edges()[0].a.y, 1.0, 1e-12);
  EXPECT_NEAR(p.edges()[1].a.y, -1.0, 1e-12);
}

TEST(GlobalPath, ProjectionGivesArcLengthAndSignedOffset) {
  const GlobalPath p = straight();
  const PathProjection a = p.project({3.0, 0.5});
  EXPECT_NEAR(a.s, 3.0, 1e-12);
  EXPECT_NEAR(a.lateral, 0.5, 1e-12);
  EXPECT_NEAR(p.project({3.0, -0.25}).lateral, -0.25, 1e-12);
  // Past the ends the path continues along its end tangents.
  const PathProjection past = p.project({12.0, -1.0});
  EXPECT_NEAR(past.s, 12.0, 1e-12);
  EXPECT_NEAR(past.lateral, -1.0, 1e-12);
  EXPECT_NEAR(p.project({-1.0, 0.0}).s, -1.0, 1e-12);
}

TEST(GlobalPath, LShapedPathProjectsOntoTheNearestLeg) {
  const std::vector<Vec2> pts{{0, 0}, {4, 0}, {4, 4}};
  const GlobalPath p = *GlobalPath::create(pts, 2.0);
  const PathProjection a = p.project({3.5, 2.0});  // 0.5 left... of the upward leg is x < 4
  EXPECT_NEAR(a.s, 6.0, 1e-12);
  EXPECT_NEAR(a.lateral, 0.5, 1e-12);
  EXPECT_NEAR(a.tangent.y, 1.0, 1e-12);
  const Vec2 mid = p.point_at(6.0);
  EXPECT_NEAR(mid.x, 4.0, 1e-12);
  EXPECT_NEAR(mid.y, 2.0, 1e-12);
  EXPECT_NEAR(p.tangent_at(1.0).x, 1.0, 1e-12);
  // point_at clamps to the ends.
  EXPECT_NEAR(p.point_at(100.0).y, 4.0, 1e-12);
}

TEST(GlobalPath, ArcWallsStayAtHalfTheAisleWidth) {
  std::vector<Vec2> pts;
  for (int i = 0; i <= 90; ++i) {
    const double a = -M_PI / 2 + M_PI / 2 * i / 90.0;  // quarter circle of radius 3 around (0, 3)
    pts.push_back({3 * std::cos(a), 3 + 3 * std::sin(a)});
  }
  const GlobalPath p = *GlobalPath::create(pts, 2.0);
  for (const Segment& e : p.edges()) {
    const double r = norm(e.a - Vec2{0, 3});
    EXPECT_TRUE(std::abs(r - 2.0) < 2e-3 || std::abs(r - 4.0) < 2e-3) << r;
  }
}

TEST(GlobalPath, RejectsDegenerateInput) {
  const std::vector<Vec2> one{{1, 1}, {1, 1}};
  EXPECT_EQ(GlobalPath::create(one, 2.0).status().code(), StatusCode::invalid_argument);
  const std::vector<Vec2> nan{{0, 0}, {NAN, 1}};
  EXPECT_FALSE(GlobalPath::create(nan, 2.0).ok());
  const std::vector<Vec2> ok{{0, 0}, {1, 0}};
  EXPECT_FALSE(GlobalPath::create(ok, 0.0).ok());
  EXPECT_FALSE(GlobalPath::create(ok, INFINITY).ok());
}

TEST(SimplifyPolyline, KeepsCornersDropsCollinearPoints) {
  const std::vector<Vec2> pts{{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}};
  const auto s = simplify_polyline(pts, 1e-6);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[1].x, 2.0);
  EXPECT_EQ(s[1].y, 0.0);
}

}  // namespace
}  // namespace agv
