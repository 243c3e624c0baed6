#include "sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace agv::sim {
namespace {

const std::string kDir = AGV_SCENARIO_DIR;

TEST(Scenario, LoadsThePaperScenarios) {
  auto s = load_scenario(kDir + "/paper-straight.yaml");
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_EQ(s->name, "paper-straight");
  EXPECT_EQ(s->aisle_width, 2.0);
  ASSERT_EQ(s->obstacles.size(), 2u);
  EXPECT_EQ(s->obstacles[0].position.x, 3.0);
  EXPECT_EQ(s->obstacles[0].position.y, -0.58);
  EXPECT_EQ(s->obstacles[1].position.x, 6.5);
  EXPECT_EQ(s->obstacles[1].position.y, 0.7);
  auto t = load_scenario(kDir + "/paper-turn.yaml");
  ASSERT_TRUE(t.ok()) << t.status().to_string();
  ASSERT_EQ(t->obstacles.size(), 2u);
  EXPECT_EQ(t->obstacles[1].position.x, 4.9);
  EXPECT_EQ(t->obstacles[1].position.y, 1.8);
}

TEST(Scenario, ArcContinuesFromThePreviousHeading) {
  auto s = parse_scenario(R"(
aisle_width: 2
path: [[0, 0], [3.5, 0], {arc: {radius: 2, angle_deg: 90}}, [5.5, 6]]
start: {x: 0, y: 0}
)");
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  auto dense = densify_path(s->path, 0.05);
  ASSERT_TRUE(dense.ok());
  // The arc ends a quarter turn left of (3.5, 0) around the centre (3.5, 2).
  bool found = false;
  for (Vec2 p : *dense) found = found || (std::abs(p.x - 5.5) < 1e-9 && std::abs(p.y - 2.0) < 1e-9);
  EXPECT_TRUE(found);
  for (std::size_t i = 1; i < dense->size(); ++i) EXPECT_LE(norm((*dense)[i] - (*dense)[i - 1]), 0.05 + 1e-9);
  // A right turn goes the other way.
  auto r = densify_path({Vec2{0, 0}, Vec2{1, 0}, PathArc{1.0, -90}}, 0.05);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->back().x, 2.0, 1e-9);
  EXPECT_NEAR(r->back().y, -1.0, 1e-9);
}

TEST(Scenario, OptionalFieldsAndDynamicObstacles) {
  auto s = parse_scenario(R"(
aisle_width: 2.5
path: [[0, 0], [10, 0]]
start: {x: 1, y: 0.2, theta: 0.1}
obstacles: [{x: 4, y: 0.3, r: 0.4, vx: -0.2}]
agvs:
  - start: {x: 9, y: 0.5, theta: 3.14159}
    path: [[9, 0.5], [0, 0.5]]
    speed: 0.3
seed: 17
goal_distance: 6
max_steps: 400
)");
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_EQ(s->seed, 17u);
  EXPECT_EQ(s->max_steps, 400);
  EXPECT_EQ(s->goal_distance, 6.0);
  EXPECT_EQ(s->obstacles[0].motion.velocity.x, -0.2);
  ASSERT_EQ(s->agvs.size(), 1u);
  EXPECT_EQ(s->agvs[0].speed, 0.3);
  EXPECT_NEAR(s->start.theta, 0.1, 1e-12);
}

// Each broken file gets one line that names the key and the line.
struct BrokenCase {
  const char* yaml;
  const char* key;
  int line;
};

TEST(Scenario, BrokenFilesNameTheKeyAndLine) {
  const BrokenCase cases[] = {
      {"path: [[0, 0], [1, 0]]\nstart: {x: 0, y: 0}\n", "aisle_width", 1},
      {"aisle_width: 2\npath:\n  - [0, 0]\n  - [1, 0]\n  - {arc: {radius: -2, angle_deg: 90}}\nstart: {x: 0, y: 0}\n",
       "path[2].arc.radius", 5},
      {"aisle_width: 2\npath: [[0, 0], [1, 0]]\nstart: {x: 0, y: 0}\nobstacles:\n  - {x: 1, y: abc, r: 0.5}\n",
       "obstacles[0].y", 5},
      {"aisle_width: 2\npath: [[0, 0], [1, 0]]\nstart: {x: 0, y: 0}\ncolour: red\n", "colour", 4},
      {"aisle_width: 2\npath: [[0, 0]]\nstart: {x: 0, y: 0}\n", "path", 2},
      {"aisle_width: 2\npath: [[0, 0], [1, 0]]\nstart: {x: 0}\n", "start.y", 3},
      {"aisle_width: 2\npath: [[0, 0], [1, 0]]\nstart: {x: 0, y: 0}\nseed: -3\n", "seed", 4},
  };
  for (const BrokenCase& c : cases) {
    auto s = parse_scenario(c.yaml, "test.yaml");
    ASSERT_FALSE(s.ok()) << c.yaml;
    const std::string msg = s.status().message();
    EXPECT_NE(msg.find(std::string("'") + c.key + "'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("test.yaml:" + std::to_string(c.line) + ":"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(Scenario, SyntaxErrorsAndMissingFilesAreReported) {
  auto bad = parse_scenario("aisle_width: [1, 2\npath: {", "x.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::parse_error);
  EXPECT_NE(bad.status().message().find("x.yaml:"), std::string::npos);
  EXPECT_EQ(load_scenario("/nonexistent/file.yaml").status().code(), StatusCode::io_error);
  EXPECT_FALSE(parse_scenario("just a string").ok());
  EXPECT_FALSE(parse_scenario("aisle_width: 2\npath: [{arc: {radius: 1, angle_deg: 90}}, [1, 0]]\nstart: {x: 0, y: 0}\n").ok());
}

}  // namespace
}  // namespace agv::sim
