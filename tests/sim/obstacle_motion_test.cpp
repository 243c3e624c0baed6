#include "sim/obstacle_motion.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>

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

// The ego of scenario `yaml` driven straight on at `speed` (negative:
// backing up) until something touches it, for at most `steps` steps: the
// contact, or nullopt.
std::optional<Contact> contact_when_driven(const std::string& yaml, double speed, int steps) {
  auto sc = parse_scenario(yaml);
  EXPECT_TRUE(sc.ok()) << sc.status().to_string();
  if (!sc.ok()) return std::nullopt;
  auto env = Environment::create(*sc, {});
  EXPECT_TRUE(env.ok()) << env.status().to_string();
  if (!env.ok()) return std::nullopt;
  StepResult r;
  for (int i = 0; i < steps && r.outcome == Outcome::running; ++i) r = env->step(0.0, speed);
  return env->contact();
}

// Collision attribution: a person walking into a standing AGV is not the
// AGV's collision; the AGV driving into one is.
TEST(ObstacleMotion, AContactIsTheEgosFaultOnlyWhenItDroveIntoIt) {
  const std::string head = "aisle_width: 2.0\npath: [[0, 0], [12, 0]]\nstart: {x: 1, y: 0}\nobstacles:\n";
  const auto walker = contact_when_driven(head + "  - {x: 1, y: 0.9, r: 0.3, path: [[1, -0.9]], speed: 1.0}\n", 0.0, 20);
  ASSERT_TRUE(walker.has_value()) << "the person walks into the standing AGV";
  EXPECT_FALSE(walker->ego_at_fault);
  EXPECT_NEAR(walker->bearing, M_PI / 2, 0.05) << "it came from the AGV's left";
  EXPECT_EQ(walker->ego_speed, 0.0);
  const auto pallet = contact_when_driven(head + "  - {x: 2.5, y: 0, r: 0.3}\n", 0.5, 40);
  ASSERT_TRUE(pallet.has_value()) << "the AGV drives straight at the pallet";
  EXPECT_TRUE(pallet->ego_at_fault);
  EXPECT_NEAR(pallet->bearing, 0.0, 1e-9) << "dead ahead";
  EXPECT_EQ(pallet->ego_speed, 0.5);
  const auto from_right_rear = contact_when_driven(head + "  - {x: 0.6, y: -0.9, r: 0.3, path: [[0.6, 0.9]], speed: 1.0}\n", 0.0, 20);
  ASSERT_TRUE(from_right_rear.has_value());
  EXPECT_LT(from_right_rear->bearing, -M_PI / 2) << "behind the AGV's right flank";
  EXPECT_GT(from_right_rear->bearing, -M_PI);
}

// Backing up: the ego reverses along its heading, under its rear safety
// field as every AGV here does; backing away from a cart that catches it up
// is not its fault.
TEST(ObstacleMotion, BackingUpIsUnderTheRearSafetyFieldAndAwayFromACartIsNoFault) {
  const std::string head = "aisle_width: 2.0\npath: [[0, 0], [12, 0]]\nstart: {x: 3, y: 0}\nobstacles:\n";
  auto sc = parse_scenario(head + "  - {x: 9, y: 0, r: 0.3}\n");
  ASSERT_TRUE(sc.ok());
  auto env = Environment::create(*sc, {});
  ASSERT_TRUE(env.ok());
  env->step(0.0, -0.2);
  EXPECT_NEAR(env->pose().x, 3.0 - 0.02, 1e-9) << "backed 2 cm";
  const auto cart = contact_when_driven(head + "  - {x: 4.2, y: 0, r: 0.3, vx: -0.5}\n", -0.2, 40);
  ASSERT_TRUE(cart.has_value()) << "the cart catches the reversing AGV up";
  EXPECT_FALSE(cart->ego_at_fault);
  // A pallet 0.6 m behind the rear face: the field stops the AGV short of it.
  auto behind = parse_scenario(head + "  - {x: 2.1, y: 0, r: 0.3}\n");
  ASSERT_TRUE(behind.ok());
  auto backing = Environment::create(*behind, {});
  ASSERT_TRUE(backing.ok());
  StepResult r;
  for (int i = 0; i < 60 && r.outcome == Outcome::running; ++i) r = backing->step(0.0, -0.2);
  EXPECT_EQ(r.outcome, Outcome::running) << "no contact: " << (backing->contact() ? backing->contact()->with : "");
  const double gap = backing->pose().x - 0.3 - (2.1 + 0.3);  // rear face to the pallet's rim
  EXPECT_GT(gap, 0.0);
  EXPECT_LT(gap, 0.15) << "it backed up to the field's margin, then stood";
  EXPECT_LT(r.reward.wait, 0.0) << "standing behind the field costs the waiting cost";
}

}  // namespace
}  // namespace agv::sim
