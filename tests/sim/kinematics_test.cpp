#include "agv/kinematics.hpp"

#include <gtest/gtest.h>

#include "sim/footprint.hpp"

namespace agv::sim {
namespace {

TEST(Kinematics, QuarterCircleEndsWhereGeometrySays) {
  const Pose2 p = drive_arc({0, 0, 0}, 1.0, M_PI / 2);
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_NEAR(p.theta, M_PI / 2, 1e-12);
  const Pose2 r = drive_arc({0, 0, 0}, -2.0, M_PI / 4);  // right, R = 0.5
  EXPECT_NEAR(r.x, 0.5, 1e-12);
  EXPECT_NEAR(r.y, -0.5, 1e-12);
}

TEST(Kinematics, ManySmallStepsEqualOneLongArc) {
  Pose2 p{1, 2, 0.3};
  for (int i = 0; i < 100; ++i) p = drive_arc(p, 0.7, 0.05);
  const Pose2 q = drive_arc({1, 2, 0.3}, 0.7, 5.0);
  EXPECT_NEAR(p.x, q.x, 1e-10);
  EXPECT_NEAR(p.y, q.y, 1e-10);
  EXPECT_NEAR(p.theta, q.theta, 1e-10);
  const Pose2 s = drive_arc({0, 0, M_PI / 2}, 0.0, 2.0);
  EXPECT_NEAR(s.x, 0.0, 1e-12);
  EXPECT_NEAR(s.y, 2.0, 1e-12);
}

TEST(Footprint, CircleContactAtTheFrontAndSide) {
  const Footprint body;  // 0.6 x 0.4
  EXPECT_TRUE(overlaps(body, {0, 0, 0}, Circle{{0.8, 0.0}, 0.5}));   // touches the front face
  EXPECT_FALSE(overlaps(body, {0, 0, 0}, Circle{{0.81, 0.0}, 0.5}));
  EXPECT_TRUE(overlaps(body, {0, 0, M_PI / 2}, Circle{{0.0, 0.8}, 0.5}));  // rotated: front now +y
  EXPECT_FALSE(overlaps(body, {0, 0, M_PI / 2}, Circle{{0.75, 0.0}, 0.5}));  // side face at x = 0.2... 0.25 gap
  EXPECT_TRUE(overlaps(body, {0, 0, M_PI / 2}, Circle{{0.7, 0.0}, 0.5}));
  // The paper's first obstacle: contact when the front corner region reaches it.
  const Circle obstacle{{3.0, -0.58}, 0.5};
  const double x_contact = 3.0 - std::sqrt(0.25 - 0.38 * 0.38) - 0.3;
  EXPECT_TRUE(overlaps(body, {x_contact + 1e-9, 0, 0}, obstacle));
  EXPECT_FALSE(overlaps(body, {x_contact - 1e-6, 0, 0}, obstacle));
}

TEST(Footprint, EdgeAndBodyContacts) {
  const Footprint body;
  EXPECT_TRUE(overlaps(body, {0, 0.8, 0}, Segment{{-5, 1}, {5, 1}}));
  EXPECT_FALSE(overlaps(body, {0, 0.79, 0}, Segment{{-5, 1}, {5, 1}}));
  // Rotated 45 degrees: the corner reaches sqrt(0.3^2 + 0.2^2) * cos(45 - atan(2/3)).
  EXPECT_TRUE(overlaps(body, {0, 0.5, M_PI / 4}, Segment{{-5, 0.85}, {5, 0.85}}));
  EXPECT_TRUE(overlaps(body, {0, 0, 0}, body, {0.55, 0, 0}));
  EXPECT_FALSE(overlaps(body, {0, 0, 0}, body, {0.65, 0, 0}));
  EXPECT_TRUE(overlaps(body, {0, 0, 0}, body, {0.5, 0.3, M_PI / 2}));
  EXPECT_TRUE(overlaps(body, {0, 0, 0}, Footprint{0.1, 0.1}, {0, 0, 0}));  // one inside the other
}

}  // namespace
}  // namespace agv::sim
