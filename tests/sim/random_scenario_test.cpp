#include "sim/random_scenario.hpp"

#include <gtest/gtest.h>

#include "agv/global_path.hpp"
#include "eval/episode.hpp"
#include "policies/scripted_policies.hpp"
#include "sim/environment.hpp"
#include "sim/footprint.hpp"

namespace agv::sim {
namespace {

TEST(RandomScenario, FollowsTable2AndLeavesAPassage) {
  const RandomScenarioConfig rc;
  ASSERT_TRUE(rc.validate().ok());
  int total_obstacles = 0, curved = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Scenario sc = random_scenario(rc, seed);
    EXPECT_EQ(sc.aisle_width, 2.0);
    EXPECT_EQ(sc.goal_distance, 5.0);
    EXPECT_GE(static_cast<int>(sc.obstacles.size()), rc.obstacles_min);
    EXPECT_LE(static_cast<int>(sc.obstacles.size()), rc.obstacles_max);
    curved += sc.path.size() > 2;
    auto env = Environment::create(sc, {});
    ASSERT_TRUE(env.ok()) << "seed " << seed << ": " << env.status().to_string();
    EXPECT_GE(env->path().length(), 9.9);
    for (const auto& o : sc.obstacles) {
      EXPECT_EQ(o.radius, 0.5);
      const double lateral = std::abs(env->path().project(o.position).lateral);
      EXPECT_GE(0.5 + lateral, rc.min_gap - 0.02) << "seed " << seed;  // the wider side's gap
      ++total_obstacles;
    }
  }
  EXPECT_GT(total_obstacles, 250);
  EXPECT_GT(curved, 60);
  EXPECT_LT(curved, 140);
}

TEST(RandomScenario, SameSeedSameScenario) {
  RandomScenarioConfig rc;
  rc.moving_probability = 1.0;
  const Scenario a = random_scenario(rc, 99), b = random_scenario(rc, 99);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].position.x, b.obstacles[i].position.x);
    EXPECT_EQ(a.obstacles[i].motion.velocity.x, b.obstacles[i].motion.velocity.x);
  }
  EXPECT_EQ(a.start.theta, b.start.theta);
}

// Other AGVs start clear of the obstacles, the ego and each other: one that
// started inside a pallet was halted by its contact at the first step and
// stood there for good (every multi-agv scene's "others touched").
TEST(RandomScenario, OtherAgvsStartClearOfEverything) {
  RandomScenarioConfig rc;
  rc.other_agvs = 3, rc.obstacles_min = 0, rc.obstacles_max = 2, rc.same_way_probability = 0.5;  // as multi-agv's busiest scenes
  const Footprint body;
  int agvs = 0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const Scenario sc = random_scenario(rc, 7000 + seed);
    for (std::size_t i = 0; i < sc.agvs.size(); ++i) {
      const Pose2& a = sc.agvs[i].start;
      for (const ObstacleSpec& o : sc.obstacles) EXPECT_FALSE(overlaps(body, a, Circle{o.position, o.radius + 0.09})) << seed;
      EXPECT_FALSE(overlaps(body, a, body, sc.start)) << seed;
      for (std::size_t j = 0; j < i; ++j) EXPECT_FALSE(overlaps(body, a, body, sc.agvs[j].start)) << seed;
    }
    agvs += static_cast<int>(sc.agvs.size());
    ASSERT_TRUE(Environment::create(sc, {}).ok()) << seed;
  }
  EXPECT_GE(agvs, 3 * 300 * 85 / 100) << "moved on along the aisle, few left out";
}

TEST(RandomScenario, OtherAgvsStartClearOfTheConfiguredBody) {
  // Bigger AGVs than the default (0.9 m x 0.6 m): the scenes are made for them,
  // so the simulator built with the same body takes every one.
  RandomScenarioConfig rc;
  rc.other_agvs = 3, rc.obstacles_min = 0, rc.obstacles_max = 2, rc.same_way_probability = 0.5;
  rc.body = {0.9, 0.6};
  EnvConfig ec;
  ec.body = rc.body;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const Scenario sc = random_scenario(rc, 7000 + seed);
    for (std::size_t i = 0; i < sc.agvs.size(); ++i)
      EXPECT_FALSE(overlaps(rc.body, sc.agvs[i].start, rc.body, sc.start)) << seed;
    const auto env = Environment::create(sc, ec);
    ASSERT_TRUE(env.ok()) << seed << ": " << env.status().message();
  }
}

TEST(RandomScenario, TheTentacleRuleSolvesMostStaticLayouts) {
  const RandomScenarioConfig rc;
  int success = 0;
  const int n = 100;
  for (int seed = 0; seed < n; ++seed) {
    auto env = Environment::create(random_scenario(rc, 1000 + seed), {});
    ASSERT_TRUE(env.ok());
    auto policy = policies::make_tentacle_rule_policy(sim::state_spec_for(env->config()), {});
    StateBuilder builder(sim::state_spec_for(env->config()));
    success += eval::run_episode(*env, *policy, builder).outcome == Outcome::success;
  }
  EXPECT_GE(success, 80) << "the generated layouts should be solvable";
}

TEST(RandomScenario, ValidateRejectsImpossibleConfigs) {
  RandomScenarioConfig rc;
  rc.min_gap = 2.0;
  EXPECT_FALSE(rc.validate().ok());
  rc = {};
  rc.obstacles_max = 0, rc.obstacles_min = 1;
  EXPECT_FALSE(rc.validate().ok());
}

}  // namespace
}  // namespace agv::sim
