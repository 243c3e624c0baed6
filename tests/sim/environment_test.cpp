#include "sim/environment.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "eval/episode.hpp"
#include "policies/scripted_policies.hpp"
#include "sim/completion.hpp"
#include "sim/random_scenario.hpp"

namespace agv::sim {
namespace {

const std::string kDir = AGV_SCENARIO_DIR;

Scenario straight_aisle() {
  Scenario s;
  s.path = {Vec2{0, 0}, Vec2{12, 0}};
  s.start = {0, 0, 0};
  s.goal_distance = 8.0;
  return s;
}

eval::EpisodeRecord run(Environment& env, policies::Policy& policy) {
  StateBuilder builder(sim::state_spec_for(env.config()));
  return eval::run_episode(env, policy, builder);
}

TEST(Environment, StraightIntoThePaperObstacleCollidesWhereGeometrySays) {
  auto sc = load_scenario(kDir + "/paper-straight.yaml");
  ASSERT_TRUE(sc.ok());
  auto env = Environment::create(*sc, {});
  ASSERT_TRUE(env.ok()) << env.status().to_string();
  auto policy = policies::make_straight_policy(0.5);
  const eval::EpisodeRecord rec = run(*env, *policy);
  ASSERT_EQ(rec.outcome, Outcome::collision);
  ASSERT_TRUE(rec.contact);
  EXPECT_EQ(rec.contact->with, "obstacle 0");
  // The front face (x + 0.3) and side (y = -0.2) of D_r meet the disk at
  // (3, -0.58), r 0.5, once x >= 3 - sqrt(0.5^2 - 0.38^2) - 0.3 = 2.375; the
  // first 5 cm step at or past it is x = 2.40, after 48 steps.
  const double x_contact = 3.0 - std::sqrt(0.25 - 0.38 * 0.38) - 0.3;
  const int step = static_cast<int>(std::ceil(x_contact / 0.05 - 1e-9));
  EXPECT_EQ(rec.steps, step);
  EXPECT_NEAR(rec.contact->at.x, step * 0.05, 1e-9);
  EXPECT_NEAR(rec.contact->at.y, 0.0, 1e-12);
  EXPECT_EQ(rec.reward.collision, -100.0);
}

TEST(Environment, TentacleRuleSucceedsOnBothPaperScenarios) {
  for (const char* name : {"paper-straight.yaml", "paper-turn.yaml"}) {
    auto sc = load_scenario(kDir + "/" + name);
    ASSERT_TRUE(sc.ok());
    auto env = Environment::create(*sc, {});
    ASSERT_TRUE(env.ok());
    auto policy = policies::make_tentacle_rule_policy(sim::state_spec_for(env->config()), {});
    const eval::EpisodeRecord rec = run(*env, *policy);
    EXPECT_EQ(rec.outcome, Outcome::success) << name << ": " << to_string(rec.outcome);
    EXPECT_FALSE(rec.contact);
  }
}

TEST(Environment, DrivingAlongThePathEarnsTangentRewardAndCompletesPerEquation1) {
  auto env = Environment::create(straight_aisle(), {});
  ASSERT_TRUE(env.ok());
  int steps = 0;
  StepResult r;
  while (env->outcome() == Outcome::running) {
    r = env->step(0.0, 0.5);
    ++steps;
    if (steps == 1) {
      EXPECT_NEAR(r.reward.tangent, 1.0, 1e-9);  // a full step along the tangent
      EXPECT_NEAR(r.reward.normal, 0.0, 1e-9);
      EXPECT_EQ(r.zone, ZoneClass::clear);
      EXPECT_EQ(r.reward.zone, 1.0);
    }
  }
  EXPECT_EQ(env->outcome(), Outcome::success);
  // Eq. (1): done at the first step past p_target (x = 8) moving along g.
  EXPECT_GT(env->pose().x, 8.0);
  EXPECT_LE(env->pose().x, 8.0 + 0.05 + 1e-9);
  EXPECT_EQ(steps, 161);
}

TEST(Completion, Equation1NeedsToBePastTheTargetAndMovingAlongThePath) {
  const Vec2 target{5, 0}, g{1, 0};
  EXPECT_TRUE(avoidance_complete({5.05, 0.3}, {5.0, 0.3}, target, g));   // crossed, moving on
  EXPECT_FALSE(avoidance_complete({4.95, 0}, {4.9, 0}, target, g));     // not there yet
  EXPECT_FALSE(avoidance_complete({5.0, 0}, {4.95, 0}, target, g));     // on the line is not past it
  EXPECT_FALSE(avoidance_complete({5.1, 0}, {5.15, 0}, target, g));     // past it but backing up
  EXPECT_FALSE(avoidance_complete({5.1, 0}, {5.1, -0.05}, target, g));  // past it, moving across
  // A target on a turn: g points along the local tangent.
  EXPECT_TRUE(avoidance_complete({1.02, 1.0}, {0.99, 0.96}, {1, 1}, {std::sqrt(0.5), std::sqrt(0.5)}));
}

TEST(Environment, StoppedShortOfTheTargetTimesOut) {
  Scenario s = straight_aisle();
  s.max_steps = 5;
  auto env = Environment::create(s, {});
  ASSERT_TRUE(env.ok());
  for (int i = 0; i < 5; ++i) env->step(0.0, 0.0);
  EXPECT_EQ(env->outcome(), Outcome::timeout);
  const StepResult after = env->step(0.0, 0.5);  // a finished episode does not move
  EXPECT_EQ(after.outcome, Outcome::timeout);
  EXPECT_EQ(env->pose().x, 0.0);
}

// r^w: a stop costs stop_cost per step (eq. (3) alone pays 0 for standing in
// front of an obstacle for ever); driving pays none.
TEST(Environment, EveryStoppedStepCostsTheWaitingCost) {
  EnvConfig cfg;
  cfg.reward.stop_cost = 0.25;
  auto env = Environment::create(straight_aisle(), cfg);
  ASSERT_TRUE(env.ok());
  const StepResult stopped = env->step(0.0, 0.0);
  EXPECT_EQ(stopped.reward.wait, -0.25);
  EXPECT_EQ(stopped.reward.zone, 0.0);
  EXPECT_EQ(stopped.reward.total(), -0.25);
  const StepResult driving = env->step(0.0, 0.5);
  EXPECT_EQ(driving.reward.wait, 0.0);
  EXPECT_GT(driving.reward.total(), 0.0);
}

// r^l: each step costs lateral_cost times the distance from the path as a
// share of the half aisle (2 m wide here), at most lateral_cost; off by default.
TEST(Environment, EveryStepOffThePathCostsItsShareOfTheHalfAisle) {
  for (const double start_y : {0.0, 0.25, -0.5, 0.75}) {
    Scenario s = straight_aisle();
    s.start = {0, start_y, 0};
    EnvConfig cfg;
    cfg.reward.lateral_cost = 2.0;
    auto env = Environment::create(s, cfg);
    ASSERT_TRUE(env.ok());
    const StepResult r = env->step(0.0, 0.5);  // straight on, parallel to the path
    EXPECT_NEAR(r.reward.lateral, -2.0 * std::min(1.0, std::abs(start_y) / 1.0), 1e-9) << start_y;
    auto plain = Environment::create(s, {});
    ASSERT_TRUE(plain.ok());
    EXPECT_EQ(plain->step(0.0, 0.5).reward.lateral, 0.0);
  }
}

TEST(Environment, ZoneClassesFollowEquation4) {
  Scenario s = straight_aisle();
  s.obstacles = {{{3.0, 0.0}, 0.3, {}}};
  // AGV centred 2.5 m before the obstacle: only D_b (3 m) reaches it.
  s.start = {0.2, 0.0, 0.0};
  auto far = Environment::create(s, {});
  ASSERT_TRUE(far.ok());
  EXPECT_EQ(classify(far->zone_contacts(0.0)), ZoneClass::warning_obstacle);
  // 1 m before it: D_s (1.5 m) hits it.
  s.start = {1.7, 0.0, 0.0};
  auto near = Environment::create(s, {});
  ASSERT_TRUE(near.ok());
  EXPECT_EQ(classify(near->zone_contacts(0.0)), ZoneClass::collision);
  // Near the left wall with no obstacle: D_b (0.8 m wide) touches the edge, D_s does not.
  Scenario w = straight_aisle();
  w.start = {0.0, 0.65, 0.0};
  auto wall = Environment::create(w, {});
  ASSERT_TRUE(wall.ok());
  EXPECT_EQ(classify(wall->zone_contacts(0.0)), ZoneClass::warning_edge);
  // A tight left turn there runs D_s into the wall.
  EXPECT_EQ(classify(wall->zone_contacts(2.0)), ZoneClass::collision);
  // In the middle of an empty aisle, straight is clear.
  auto clear = Environment::create(straight_aisle(), {});
  EXPECT_EQ(classify(clear->zone_contacts(0.0)), ZoneClass::clear);
}

TEST(Environment, EdgeContactEndsTheEpisode) {
  Scenario s = straight_aisle();
  s.start = {1.0, 0.0, 0.6};  // heading into the left wall
  auto env = Environment::create(s, {});
  ASSERT_TRUE(env.ok());
  while (env->outcome() == Outcome::running) env->step(0.0, 0.5);
  EXPECT_EQ(env->outcome(), Outcome::edge);
  ASSERT_TRUE(env->contact());
  EXPECT_EQ(env->contact()->with, "edge");
}

TEST(Environment, OtherAgvsMoveAndCanBeHit) {
  Scenario s = straight_aisle();
  AgvSpec other;
  other.start = {6.0, 0.0, M_PI};
  other.path = {Vec2{6.0, 0.0}, Vec2{-2.0, 0.0}};
  other.speed = 0.5;
  s.agvs.push_back(other);
  auto env = Environment::create(s, {});
  ASSERT_TRUE(env.ok());
  while (env->outcome() == Outcome::running) env->step(0.0, 0.5);
  EXPECT_EQ(env->outcome(), Outcome::collision);
  EXPECT_EQ(env->contact()->with, "agv 0");
  EXPECT_NEAR(env->pose().x, 2.7, 0.06);  // they close at 1 m/s from 6 m apart, bodies 0.6 m long
}

TEST(Environment, RejectsBrokenScenarios) {
  Scenario s = straight_aisle();
  s.obstacles = {{{0.2, 0.0}, 0.3, {}}};
  EXPECT_FALSE(Environment::create(s, {}).ok());  // starts inside an obstacle
  Scenario g = straight_aisle();
  g.goal_distance = 50;
  EXPECT_FALSE(Environment::create(g, {}).ok());  // goal beyond the path
  Scenario n = straight_aisle();
  n.start.x = NAN;
  EXPECT_FALSE(Environment::create(n, {}).ok());
  auto env = Environment::create(straight_aisle(), {});
  env->step(NAN, 0.5);  // an unusable command stops the AGV
  EXPECT_EQ(env->pose().x, 0.0);
}

TEST(Environment, RefusesOtherAgvsThatStartInsideSomething) {
  auto with_agv_at = [](Pose2 start) {
    Scenario s = straight_aisle();
    s.obstacles = {{{4.0, 0.6}, 0.3, {}}};
    AgvSpec clear;
    clear.start = {8.0, -0.4, M_PI};
    clear.path = {Vec2{8.0, -0.4}, Vec2{0.0, -0.4}};
    AgvSpec other = clear;
    other.start = start;
    other.path = {start.position(), Vec2{0.0, start.y}};
    s.agvs = {clear, other};
    return Environment::create(s, {});
  };
  EXPECT_TRUE(with_agv_at({6.0, -0.4, M_PI}).ok());
  const auto in_obstacle = with_agv_at({4.2, 0.4, M_PI});
  ASSERT_FALSE(in_obstacle.ok());
  EXPECT_EQ(in_obstacle.status().message(), "agvs[1] starts overlapping obstacle 0");
  const auto on_the_ego = with_agv_at({0.3, 0.1, M_PI});
  ASSERT_FALSE(on_the_ego.ok());
  EXPECT_EQ(on_the_ego.status().message(), "agvs[1] starts overlapping the AGV's start pose");
  const auto on_another = with_agv_at({8.3, -0.3, M_PI});
  ASSERT_FALSE(on_another.ok());
  EXPECT_EQ(on_another.status().message(), "agvs[1] starts overlapping agvs[0]");
  EXPECT_FALSE(with_agv_at({NAN, 0.0, 0.0}).ok());
}

TEST(Environment, SeededEpisodesRepeatExactly) {
  RandomScenarioConfig rc;
  rc.moving_probability = 0.5;
  rc.other_agvs = 1;
  for (std::uint64_t seed : {3u, 11u}) {
    const Scenario sc = random_scenario(rc, seed);
    auto a = Environment::create(sc, {});
    auto b = Environment::create(sc, {});
    ASSERT_TRUE(a.ok() && b.ok()) << a.status().to_string();
    auto pa = policies::make_tentacle_rule_policy(sim::state_spec_for(a->config()), {});
    auto pb = policies::make_tentacle_rule_policy(sim::state_spec_for(b->config()), {});
    const auto ra = run(*a, *pa), rb = run(*b, *pb);
    ASSERT_EQ(ra.trajectory.size(), rb.trajectory.size());
    for (std::size_t i = 0; i < ra.trajectory.size(); ++i) {
      EXPECT_EQ(ra.trajectory[i].x, rb.trajectory[i].x);
      EXPECT_EQ(ra.trajectory[i].y, rb.trajectory[i].y);
    }
    EXPECT_EQ(ra.reward.total(), rb.reward.total());
  }
  const auto r3 = random_scenario(rc, 3), r4 = random_scenario(rc, 4);
  EXPECT_NE(r3.start.y, r4.start.y);
}

}  // namespace
}  // namespace agv::sim

namespace agv::sim {
namespace {

// A person walking across the aisle through a standing AGV: a blind walker
// walks into it (not the AGV's fault), a yielding one waits beside it and
// goes on when the AGV has gone.
TEST(Environment, AYieldingPersonWaitsForTheAgvABlindOneWalksIntoIt) {
  auto scene = [](bool yields) {
    Scenario s = straight_aisle();
    ObstacleSpec person;
    person.position = {2.0, 1.5};
    person.radius = 0.3;
    person.motion.waypoints = {{2.0, -1.5}};
    person.motion.speed = 1.0;
    person.motion.yields = yields;
    s.obstacles.push_back(person);
    s.path = {Vec2{-2, 0}, Vec2{12, 0}};
    s.start = {2.0, 0.0, 0.0};
    return *Environment::create(s, {});
  };
  Environment blind = scene(false);
  for (int i = 0; i < 40 && blind.outcome() == Outcome::running; ++i) blind.step(0.0, 0.0);
  ASSERT_EQ(blind.outcome(), Outcome::collision);
  EXPECT_FALSE(blind.contact()->ego_at_fault);

  Environment yielding = scene(true);
  for (int i = 0; i < 40; ++i) yielding.step(0.0, 0.0);  // the AGV stands 4 s
  EXPECT_EQ(yielding.outcome(), Outcome::running);
  const Vec2 waiting = yielding.obstacles()[0].circle.center;
  EXPECT_GT(waiting.y, 0.2 + 0.3);  // beside the body (half width 0.2), not in it
  for (int i = 0; i < 30; ++i) yielding.step(0.0, 0.5);  // the AGV drives on 1.5 m
  EXPECT_NE(yielding.outcome(), Outcome::collision);
  EXPECT_LT(yielding.obstacles()[0].circle.center.y, waiting.y - 0.5) << "it walks on once the way is free";
}

}  // namespace
}  // namespace agv::sim
