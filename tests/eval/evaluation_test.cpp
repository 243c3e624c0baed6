#include <gtest/gtest.h>

#include <cmath>

#include "agv/global_path.hpp"
#include "eval/evaluation.hpp"
#include "eval/suites.hpp"
#include "policies/scripted_policies.hpp"

namespace agv::eval {
namespace {

TEST(Suites, NarrowPassageLeavesHalfAMetre) {
  auto suite = make_suite("narrow-passage", 50, 1);
  ASSERT_TRUE(suite.ok()) << suite.status().to_string();
  ASSERT_EQ(suite->size(), 50u);
  for (const sim::Scenario& sc : *suite) {
    ASSERT_EQ(sc.obstacles.size(), 1u);
    const auto& o = sc.obstacles[0];
    // The wider of the two gaps between the disk and the walls at y = +-1.
    const double gap = std::max(1.0 - (o.position.y + o.radius), (o.position.y - o.radius) + 1.0);
    EXPECT_GE(gap, 0.50 - 1e-9);
    EXPECT_LE(gap, 0.60 + 1e-9);
  }
}

TEST(Suites, CrossingPeopleMeetTheAgvAndAttributionSeparatesTheirContacts) {
  auto crossing = make_suite("crossing", 60, 1);
  ASSERT_TRUE(crossing.ok());
  for (const auto& sc : *crossing) {
    int people = 0;
    for (const auto& o : sc.obstacles) people += !o.motion.waypoints.empty();
    EXPECT_EQ(people, 1);
  }
  // They cross where the AGV goes: one driving blindly straight meets some of them.
  auto blind = evaluate([] { return Result<std::unique_ptr<policies::Policy>>(policies::make_straight_policy(0.5)); }, *crossing);
  ASSERT_TRUE(blind.ok());
  EXPECT_GT(blind->collision_rate, 0.1);
  auto rule = evaluate(*planner_factory("tentacle-rule", nullptr), *crossing);
  ASSERT_TRUE(rule.ok());
  EXPECT_LE(rule->at_fault_collision_rate, rule->collision_rate);
}

TEST(Suites, TheValidationMixSplitsOverTheChosenSuites) {
  // All five by default: multi-agv and random-dynamic scenes bring other AGVs.
  const auto all = validation_mix(20);
  ASSERT_EQ(all.size(), 20u);
  int with_agvs = 0;
  for (const auto& sc : all) with_agvs += !sc.agvs.empty();
  EXPECT_GE(with_agvs, 8);
  // random-static alone: seed set 0 of that suite, nothing else.
  const auto statics = validation_mix(20, {"random-static"});
  auto expected = make_suite("random-static", 20, 0);
  ASSERT_TRUE(expected.ok());
  ASSERT_EQ(statics.size(), 20u);
  for (std::size_t i = 0; i < statics.size(); ++i) {
    EXPECT_TRUE(statics[i].agvs.empty());
    EXPECT_EQ(statics[i].seed, (*expected)[i].seed);
  }
}

TEST(Suites, NamedSuitesAndErrors) {
  auto paper = make_suite("paper-turn", 500, 1);
  ASSERT_TRUE(paper.ok());
  EXPECT_EQ(paper->size(), 1u);
  auto dynamic = make_suite("random-dynamic", 40, 1);
  ASSERT_TRUE(dynamic.ok());
  int moving = 0;
  for (const auto& sc : *dynamic) {
    EXPECT_EQ(sc.agvs.size(), 1u);
    for (const auto& o : sc.obstacles) moving += o.motion.moves();
  }
  EXPECT_GT(moving, 5);
  auto dense = make_suite("density-2", 20, 1);
  ASSERT_TRUE(dense.ok());
  for (const auto& sc : *dense) EXPECT_LE(sc.obstacles.size(), 2u);
  EXPECT_FALSE(make_suite("no-such-suite", 10, 1).ok());
  EXPECT_FALSE(make_suite("density-99", 10, 1).ok());
  // Evaluation seeds are disjoint from training seeds (< 2^32) and between sets.
  EXPECT_GE(evaluation_scenarios({}, 1, 0)[0].seed, std::uint64_t{1} << 40);
  EXPECT_NE(evaluation_scenarios({}, 1, 0)[0].seed, evaluation_scenarios({}, 1, 1)[0].seed);
}

TEST(Baselines, ApfAndTentacleRuleDriveThePaperScenarios) {
  for (const char* planner : {"apf", "tentacle-rule"}) {
    auto factory = planner_factory(planner, nullptr);
    ASSERT_TRUE(factory.ok());
    for (const char* suite : {"paper-straight", "paper-turn"}) {
      auto s = evaluate(*factory, *make_suite(suite, 1, 1));
      ASSERT_TRUE(s.ok());
      EXPECT_EQ(s->success_rate, 1.0) << planner << " on " << suite;
      EXPECT_GT(s->mean_min_clearance, 0.0);
    }
  }
  EXPECT_FALSE(planner_factory("drl", nullptr).ok());  // needs a model
  EXPECT_FALSE(planner_factory("teleport", nullptr).ok());
}

TEST(Evaluate, ScenariosOnSeveralThreadsGiveTheSerialResults) {
  // Reactive other AGVs (the tentacle rule and the shipped model), people
  // crossing, the fleet's run: every episode alone in its thread.
  auto scenarios = make_suite("random-dynamic", 12, 3);
  ASSERT_TRUE(scenarios.ok());
  auto rule = planner_factory("tentacle-rule", nullptr);
  ASSERT_TRUE(rule.ok());
  const EpisodeOptions opts{.fleet = true};
  std::vector<EpisodeRecord> serial_records, parallel_records;
  auto serial = evaluate(*rule, *scenarios, {}, &serial_records, opts, 1);
  auto parallel = evaluate(*rule, *scenarios, {}, &parallel_records, opts, 3);
  ASSERT_TRUE(serial.ok() && parallel.ok());
  ASSERT_EQ(parallel->per_episode.size(), scenarios->size());
  ASSERT_EQ(parallel_records.size(), scenarios->size());
  int moved_others = 0;
  for (std::size_t i = 0; i < scenarios->size(); ++i) {
    const EpisodeMetrics &a = serial->per_episode[i], &b = parallel->per_episode[i];
    EXPECT_EQ(a.outcome, b.outcome) << i;
    EXPECT_EQ(a.steps, b.steps) << i;
    EXPECT_EQ(a.reward, b.reward) << i;
    EXPECT_EQ(a.contact_with, b.contact_with) << i;
    EXPECT_EQ(a.agents_arrived, b.agents_arrived) << i;
    const auto &ta = serial_records[i].trajectory, &tb = parallel_records[i].trajectory;
    ASSERT_EQ(ta.size(), tb.size()) << i;
    EXPECT_EQ(ta.back().x, tb.back().x) << i;
    EXPECT_EQ(ta.back().y, tb.back().y) << i;
    moved_others += a.agents_driven;
  }
  EXPECT_GT(moved_others, 0);  // the scenes had AGVs that drive themselves
  EXPECT_EQ(serial->success_rate, parallel->success_rate);
  EXPECT_EQ(serial->mean_rms_lateral, parallel->mean_rms_lateral);
  EXPECT_EQ(serial->agents_contact_rate, parallel->agents_contact_rate);
  EXPECT_EQ(serial->fleet_arrival_rate, parallel->fleet_arrival_rate);
}

TEST(Evaluate, AFailingScenarioIsReportedAsASerialRunReportsIt) {
  auto scenarios = make_suite("random-static", 9, 1);
  ASSERT_TRUE(scenarios.ok());
  // Scenarios 4 and 6 cannot be created: another AGV starts on the ego.
  for (std::size_t i : {4u, 6u}) {
    sim::AgvSpec on_ego;
    on_ego.start = (*scenarios)[i].start;
    on_ego.path = {on_ego.start.position(), on_ego.start.position() + Vec2{3.0, 0.0}};
    (*scenarios)[i].agvs = {on_ego};
    (*scenarios)[i].name = "broken-" + std::to_string(i);
  }
  auto rule = planner_factory("tentacle-rule", nullptr);
  ASSERT_TRUE(rule.ok());
  for (int jobs : {1, 2, 4}) {
    std::vector<EpisodeRecord> records;
    auto r = evaluate(*rule, *scenarios, {}, &records, {}, jobs);
    ASSERT_FALSE(r.ok()) << jobs;
    EXPECT_EQ(r.status().message(), "broken-4: agvs[0] starts overlapping the AGV's start pose") << jobs;
  }
}

TEST(Metrics, MeasureAStraightDriveExactly) {
  // Straight down the middle of an empty aisle: no deviation, path ratio 1,
  // no curvature change, the time the kinematics give.
  sim::Scenario sc;
  sc.path = {Vec2{0, 0}, Vec2{10, 0}};
  sc.start = {0, 0, 0};
  sc.goal_distance = 5.0;
  auto env = sim::Environment::create(sc, {});
  ASSERT_TRUE(env.ok());
  const sim::Environment initial = *env;
  auto policy = policies::make_straight_policy(0.5);
  StateBuilder builder(sim::state_spec_for({}));
  const EpisodeRecord rec = run_episode(*env, *policy, builder);
  const EpisodeMetrics m = measure(initial, rec);
  EXPECT_EQ(m.outcome, sim::Outcome::success);
  EXPECT_EQ(m.max_lateral, 0.0);
  EXPECT_NEAR(m.path_ratio, 1.01, 1e-9);   // 101 steps of 5 cm to pass the target at 5 m
  EXPECT_NEAR(m.time_s, 10.1, 1e-9);
  EXPECT_EQ(m.curvature_change, 0.0);
  EXPECT_EQ(m.rms_jerk, 0.0);
  EXPECT_TRUE(std::isnan(m.return_distance));  // no obstacle to return from
  EXPECT_EQ(rec.decision_us.size(), static_cast<std::size_t>(rec.steps));
}

TEST(Metrics, SummaryRatesAndStaticCollisions) {
  EpisodeMetrics ok, hit, timeout;
  ok.outcome = sim::Outcome::success, ok.time_s = 10.0, ok.path_ratio = 1.1;
  hit.outcome = sim::Outcome::collision, hit.static_collision = true;
  timeout.outcome = sim::Outcome::timeout;
  const EvalSummary s = summarize({ok, hit, timeout, ok}, {1.0, 2.0, 3.0, 100.0});
  EXPECT_EQ(s.episodes, 4);
  EXPECT_DOUBLE_EQ(s.success_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.collision_rate, 0.25);
  EXPECT_DOUBLE_EQ(s.static_collision_rate, 0.25);
  EXPECT_DOUBLE_EQ(s.timeout_rate, 0.25);
  EXPECT_DOUBLE_EQ(s.mean_time_s, 10.0);        // successes only
  EXPECT_DOUBLE_EQ(s.mean_path_ratio, 1.1);
  EXPECT_DOUBLE_EQ(s.decision_p50_us, 3.0);
  EXPECT_TRUE(std::isnan(s.fleet_arrival_rate)) << "no fleet's run";
}

// The fleet's share counts the ego (its success) with the AGVs that drive
// themselves (their arrivals), over the episodes that had the fleet's run.
TEST(Metrics, FleetArrivalCountsTheEgoWithTheOthers) {
  EpisodeMetrics two, one, alone;
  two.outcome = sim::Outcome::success, two.fleet_run = true, two.agents_driven = 2, two.agents_arrived = 1;
  one.outcome = sim::Outcome::timeout, one.fleet_run = true, one.agents_driven = 1, one.agents_arrived = 0;
  alone.outcome = sim::Outcome::success, alone.fleet_run = true;  // no others: not a fleet
  const EvalSummary s = summarize({two, one, alone});
  EXPECT_DOUBLE_EQ(s.fleet_arrival_rate, 2.0 / 5.0);
  EXPECT_DOUBLE_EQ(s.agents_arrival_rate, 1.0 / 3.0);
}

}  // namespace
}  // namespace agv::eval
