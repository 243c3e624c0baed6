#include "sim/obstacle_motion.hpp"

#include <gtest/gtest.h>

#include "sim/environment.hpp"
#include "sim/scenario.hpp"

namespace agv::sim {
namespace {

TEST(ObstacleMotion, WaypointsAtSpeedAfterTheStartTimeThenStay) {
  ObstacleMotion m;
  m.waypoints = {Vec2{2, 0}, Vec2{2, 2}};
  m.speed = 1.0;
  m.start_time = 1.0;
  const Vec2 start{0, 0};
  EXPECT_EQ(m.position_at(start, 0.5).x, 0.0);  // still before its start time
  EXPECT_NEAR(m.position_at(start, 2.5).x, 1.5, 1e-12);
  EXPECT_NEAR(m.position_at(start, 4.0).x, 2.0, 1e-12);  // 3 m along: round the corner
  EXPECT_NEAR(m.position_at(start, 4.0).y, 1.0, 1e-12);
  EXPECT_NEAR(m.position_at(start, 100.0).y, 2.0, 1e-12);  // stays at the last waypoint
  EXPECT_TRUE(m.moves());
}

TEST(ObstacleMotion, ALoopReturnsToItsStartAndGoesRoundAgain) {
  ObstacleMotion m;
  m.waypoints = {Vec2{1, 0}};
  m.speed = 0.5;
  m.loop = true;  // 0 -> 1 -> 0: a 2 m round
  const Vec2 start{0, 0};
  EXPECT_NEAR(m.position_at(start, 1.0).x, 0.5, 1e-12);
  EXPECT_NEAR(m.position_at(start, 3.0).x, 0.5, 1e-12);  // on its way back
  EXPECT_NEAR(m.position_at(start, 5.0).x, 0.5, 1e-12);  // second round
}

TEST(ObstacleMotion, ScenarioFilesDescribeIt) {
  const std::string head = "aisle_width: 2.0\npath: [[0, 0], [12, 0]]\nstart: {x: 0.5, y: 0}\n";
  auto sc = parse_scenario(head + "obstacles:\n  - {x: 6, y: 1.4, r: 0.3, path: [[6, -1.4]], speed: 1.0, start_time: 2.5, loop: true}\n");
  ASSERT_TRUE(sc.ok()) << sc.status().to_string();
  const ObstacleMotion& m = sc->obstacles[0].motion;
  EXPECT_EQ(m.waypoints.size(), 1u);
  EXPECT_EQ(m.speed, 1.0);
  EXPECT_EQ(m.start_time, 2.5);
  EXPECT_TRUE(m.loop);
  EXPECT_NE(parse_scenario(head + "obstacles:\n  - {x: 6, y: 0, r: 0.3, vx: 1, path: [[6, 1]], speed: 1}\n").status().message().find("not both"),
            std::string::npos);
  EXPECT_NE(parse_scenario(head + "obstacles:\n  - {x: 6, y: 0, r: 0.3, path: [[6, 1]]}\n").status().message().find("needs a speed"),
            std::string::npos);
  EXPECT_NE(parse_scenario(head + "obstacles:\n  - {x: 6, y: 0, r: 0.3, speed: 1}\n").status().message().find("goes with a path"),
            std::string::npos);
}

// Collision attribution: a person walking into a standing AGV is not the
// AGV's collision; the AGV driving into one is.
TEST(ObstacleMotion, AContactIsTheEgosFaultOnlyWhenItDroveIntoIt) {
  const std::string head = "aisle_width: 2.0\npath: [[0, 0], [12, 0]]\nstart: {x: 1, y: 0}\n";
  auto walker = parse_scenario(head + "obstacles:\n  - {x: 1, y: 0.9, r: 0.3, path: [[1, -0.9]], speed: 1.0}\n");
  ASSERT_TRUE(walker.ok());
  auto env = Environment::create(*walker, {});
  ASSERT_TRUE(env.ok()) << env.status().to_string();
  StepResult r;
  for (int i = 0; i < 20 && r.outcome == Outcome::running; ++i) r = env->step(0.0, 0.0);  // standing still
  ASSERT_EQ(r.outcome, Outcome::collision);
  EXPECT_FALSE(env->contact()->ego_at_fault);

  auto pallet = parse_scenario(head + "obstacles:\n  - {x: 2.5, y: 0, r: 0.3}\n");
  ASSERT_TRUE(pallet.ok());
  auto env2 = Environment::create(*pallet, {});
  ASSERT_TRUE(env2.ok());
  r = {};
  for (int i = 0; i < 40 && r.outcome == Outcome::running; ++i) r = env2->step(0.0, 0.5);  // driving straight at it
  ASSERT_EQ(r.outcome, Outcome::collision);
  EXPECT_TRUE(env2->contact()->ego_at_fault);
}

// Backing up: the ego reverses along its heading; backing away from a cart
// that catches it up is not its fault, backing into a pallet behind it is.
TEST(ObstacleMotion, BackingUpIntoSomethingIsTheEgosFaultAwayFromItIsNot) {
  const std::string head = "aisle_width: 2.0\npath: [[0, 0], [12, 0]]\nstart: {x: 3, y: 0}\n";
  auto cart = parse_scenario(head + "obstacles:\n  - {x: 4.2, y: 0, r: 0.3, vx: -0.5}\n");
  ASSERT_TRUE(cart.ok());
  auto env = Environment::create(*cart, {});
  ASSERT_TRUE(env.ok());
  StepResult r = env->step(0.0, -0.2);
  EXPECT_NEAR(env->pose().x, 3.0 - 0.02, 1e-9) << "backed 2 cm";
  for (int i = 0; i < 40 && r.outcome == Outcome::running; ++i) r = env->step(0.0, -0.2);
  ASSERT_EQ(r.outcome, Outcome::collision);
  EXPECT_FALSE(env->contact()->ego_at_fault);

  auto pallet = parse_scenario(head + "obstacles:\n  - {x: 2.2, y: 0, r: 0.3}\n");
  ASSERT_TRUE(pallet.ok());
  auto env2 = Environment::create(*pallet, {});
  ASSERT_TRUE(env2.ok());
  r = {};
  for (int i = 0; i < 40 && r.outcome == Outcome::running; ++i) r = env2->step(0.0, -0.2);
  ASSERT_EQ(r.outcome, Outcome::collision);
  EXPECT_TRUE(env2->contact()->ego_at_fault);
}

}  // namespace
}  // namespace agv::sim
