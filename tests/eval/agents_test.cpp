// Other AGVs as agents: blind ones drive through whatever stands on their
// path (their contacts recorded, the ego's not its fault); ones with a
// planner see with their own laser and stop or swerve, under a safety stop.
#include "eval/agent_drivers.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "eval/evaluation.hpp"
#include "eval/suites.hpp"
#include "sim/scenario.hpp"

namespace agv::eval {
namespace {

const std::string kAisle = "aisle_width: 2.0\npath: [[0, 0], [20, 0]]\nstart: {x: 1, y: 0}\n";

Result<sim::Environment> scene(const std::string& yaml) {
  auto sc = sim::parse_scenario(kAisle + yaml);
  if (!sc.ok()) return sc.status();
  auto env = sim::Environment::create(*sc, {});
  if (!env.ok()) return env.status();
  AGV_RETURN_IF_ERROR(attach_agent_drivers(*env, *sc));
  return env;
}

// The ego stands still; another AGV comes straight at it along the same line.
sim::Outcome stand_while_it_comes(const std::string& planner) {
  auto env = scene("agvs:\n  - {start: {x: 5, y: 0, theta: 3.14159265}, path: [[5, 0], [0, 0]], speed: 0.5, planner: " + planner + "}\n");
  EXPECT_TRUE(env.ok()) << env.status().to_string();
  if (!env.ok()) return sim::Outcome::running;
  sim::StepResult r;
  for (int i = 0; i < 120 && r.outcome == sim::Outcome::running; ++i) r = env->step(0.0, 0.0);
  if (r.outcome == sim::Outcome::collision) {
    EXPECT_FALSE(env->contact()->ego_at_fault) << "the ego stood still";
  }
  return r.outcome;
}

// What a timeout stood for: an AGV nose to nose is measured to its body, as
// an obstacle to its rim, so it is named before the obstacle 0.1 m farther
// off (measured to its centre it would lie 0.2 m beyond that obstacle).
TEST(Agents, TheNearestAtTheEndIsMeasuredToAnotherAgvsBody) {
  auto env = scene("obstacles:\n  - {x: 1.0, y: 0.9, r: 0.1}\n"
                   "agvs:\n  - {start: {x: 2.0, y: 0, theta: 3.14159265}, path: [[2.0, 0], [0, 0]], speed: 0.5}\n");
  ASSERT_TRUE(env.ok()) << env.status().to_string();
  EpisodeMetrics m;
  note_nearest_at_end(*env, m);
  EXPECT_EQ(m.nearest_at_end, "agv 0");
  EXPECT_NEAR(m.gap_at_end, 0.7, 1e-9) << "from the ego's centre to the other's front face";
}

TEST(Agents, ABlindAgvDrivesIntoAWaitingOneAReactiveOneDoesNot) {
  EXPECT_EQ(stand_while_it_comes("blind"), sim::Outcome::collision);
  EXPECT_EQ(stand_while_it_comes("tentacle-rule"), sim::Outcome::running);
  EXPECT_EQ(stand_while_it_comes("drl"), sim::Outcome::running);
}

TEST(Agents, EveryContactOfAnotherAgvIsRecorded) {
  // A pallet on the other AGV's path; the ego waits far behind it.
  const std::string pallet = "obstacles:\n  - {x: 6, y: 0, r: 0.3}\n";
  for (const char* planner : {"blind", "tentacle-rule"}) {
    auto env = scene(pallet + "agvs:\n  - {start: {x: 9, y: 0, theta: 3.14159265}, path: [[9, 0], [3.5, 0]], speed: 0.5, planner: " +
                     planner + "}\n");
    ASSERT_TRUE(env.ok()) << env.status().to_string();
    for (int i = 0; i < 150 && env->outcome() == sim::Outcome::running; ++i) env->step(0.0, 0.0);
    if (std::string(planner) == "blind") {
      ASSERT_EQ(env->agent_contacts().size(), 1u) << "driving through the pallet is one contact, not one per step";
      EXPECT_EQ(env->agent_contacts()[0].kind, sim::Contact::Kind::obstacle);
      EXPECT_EQ(env->agent_contacts()[0].index, 0);
      EXPECT_TRUE(env->agent_contacts()[0].at_fault) << "it drove into a pallet";
    } else {
      EXPECT_TRUE(env->agent_contacts().empty()) << "the tentacle rule drives round the pallet or stops";
    }
  }
}

// A cart that does not yield drives into an AGV parked at its path end: the
// contact is recorded, as the AGV's doing only when it moved towards it.
TEST(Agents, AnotherAgvHitWhileStandingIsNotAtFault) {
  auto env = scene("obstacles:\n  - {x: 12, y: 0, r: 0.3, vx: -0.5}\n"
                   "agvs:\n  - {start: {x: 9, y: 0, theta: 0}, path: [[9, 0], [9.2, 0]], speed: 0.5, planner: tentacle-rule}\n");
  ASSERT_TRUE(env.ok()) << env.status().to_string();
  for (int i = 0; i < 120 && env->outcome() == sim::Outcome::running; ++i) env->step(0.0, 0.0);
  ASSERT_EQ(env->agent_contacts().size(), 1u);
  EXPECT_EQ(env->agent_contacts()[0].kind, sim::Contact::Kind::obstacle);
  EXPECT_FALSE(env->agent_contacts()[0].at_fault) << "it stood parked when the cart came";
}

// Once the ego has succeeded it leaves the aisle: an AGV coming the other way
// along the same line, stopped by the ego standing on its path, drives on to
// its path end in the fleet's run, and nothing moves after that.
TEST(Agents, TheFleetsRunDrivesTheOthersOnOnceTheEgoHasLeft) {
  auto env = scene("goal_distance: 2\nagvs:\n  - {start: {x: 8, y: 0, theta: 3.14159265}, path: [[8, 0], [0, 0]], speed: 0.5, "
                   "planner: tentacle-rule}\n");
  ASSERT_TRUE(env.ok()) << env.status().to_string();
  EXPECT_FALSE(env->step_fleet()) << "not before the ego has succeeded";
  EXPECT_EQ(env->steps(), 0);
  while (env->outcome() == sim::Outcome::running) env->step(0.0, 0.5);
  ASSERT_EQ(env->outcome(), sim::Outcome::success);
  const Pose2 ego = env->pose();
  EXPECT_FALSE(env->other_agvs()[0].arrived);
  int steps = 0;
  while (env->step_fleet()) ++steps;
  EXPECT_TRUE(env->other_agvs()[0].arrived) << "after " << steps << " steps of the fleet's run";
  EXPECT_TRUE(env->agent_contacts().empty()) << "the ego had left: nothing in its way";
  EXPECT_LT(env->other_agvs()[0].pose.x, ego.x - 1.0) << "it passed where the ego stood";
  EXPECT_LE(env->steps(), env->fleet_max_steps());
  const Pose2 parked = env->other_agvs()[0].pose;
  EXPECT_FALSE(env->step_fleet()) << "every driven AGV arrived";
  EXPECT_EQ(env->other_agvs()[0].pose.x, parked.x);
}

TEST(Agents, ScenarioFilesNameThePlanner) {
  EXPECT_NE(sim::parse_scenario(kAisle + "agvs:\n  - {start: {x: 5, y: 0}, path: [[5, 0], [9, 0]], planner: psychic}\n")
                .status().message().find("expected blind | tentacle-rule | drl"),
            std::string::npos);
  EXPECT_NE(sim::parse_scenario(kAisle + "agvs:\n  - {start: {x: 5, y: 0}, path: [[5, 0], [9, 0]], model: m.onnx}\n")
                .status().message().find("goes with planner: drl"),
            std::string::npos);
  EXPECT_EQ(scene("agvs:\n  - {start: {x: 5, y: 0}, path: [[5, 0], [9, 0]], planner: drl, model: /no/such.onnx}\n").status().code(),
            StatusCode::io_error);
  auto blind = sim::parse_scenario(kAisle + "agvs:\n  - {start: {x: 5, y: 0}, path: [[5, 0], [9, 0]]}\n");
  ASSERT_TRUE(blind.ok());
  EXPECT_EQ(blind->agvs[0].planner, "blind") << "files keep their meaning";
}

TEST(Agents, TheProtectiveFieldCoversTheBrakingDistanceAhead) {
  const sim::Footprint body;
  const LaserConfig laser;
  std::vector<float> scan(static_cast<std::size_t>(laser.beams), INFINITY);
  const std::size_t ahead = static_cast<std::size_t>(laser.beams / 2);  // the beam straight ahead
  scan[ahead] = 0.3f;  // a return 0.6 m ahead of the body centre
  EXPECT_TRUE(sim::protective_field_blocked({}, body, laser, scan, 0.5)) << "at 0.5 m/s the field reaches 0.3 + 0.1 + 0.05 + 0.25 = 0.7 m from the centre";
  EXPECT_FALSE(sim::protective_field_blocked({}, body, laser, scan, 0.0)) << "standing, nothing to brake for";
  scan[ahead] = 1.5f;
  EXPECT_FALSE(sim::protective_field_blocked({}, body, laser, scan, 0.5));
  EXPECT_TRUE(sim::protective_field_blocked({}, body, laser, scan, 1.5)) << "faster needs a longer field";
}

// "self": the planner under evaluation drives the other AGVs too (the
// paper's multi-AGV setting); without one it is refused. A driven AGV parks
// at its path end and counts as arrived.
TEST(Agents, SelfPlayAgvsUseThePlannerUnderEvaluationAndParkAtTheirEnd) {
  auto sc = sim::parse_scenario(kAisle + "agvs:\n  - {start: {x: 4, y: -0.5}, path: [[4, -0.5], [8, -0.5]], speed: 0.5, planner: self}\n");
  ASSERT_TRUE(sc.ok()) << sc.status().to_string();
  auto env = sim::Environment::create(*sc, {});
  ASSERT_TRUE(env.ok());
  EXPECT_FALSE(attach_agent_drivers(*env, *sc).ok()) << "self needs a planner under evaluation";
  auto rule = planner_factory("tentacle-rule", nullptr);
  ASSERT_TRUE(rule.ok());
  ASSERT_TRUE(attach_agent_drivers(*env, *sc, nullptr, &*rule).ok());
  for (int i = 0; i < 150; ++i) env->step(0.0, 0.0);  // the ego waits; the other drives its 4 m
  const sim::OtherAgv& other = env->other_agvs()[0];
  EXPECT_TRUE(other.arrived);
  EXPECT_NEAR(other.pose.x, 8.0, 0.5);
  EXPECT_EQ(other.speed_now, 0.0);
}

// A driven AGV's planner is told the speed it drove, not the one it
// commanded: held by its safety stop it stands, and a planner that took the
// command for motion would read the standing returns ahead as closing in
// (every other step: a stop for a closer, then a drive the field holds).
class AlwaysDrive : public policies::Policy {
 public:
  explicit AlwaysDrive(std::vector<double>* seen) : seen_(seen) {}
  std::string name() const override { return "always-drive"; }
  policies::Command act(const policies::PolicyInput& in) override {
    seen_->push_back(in.speed);
    return {0.0, 0.5};
  }

 private:
  std::vector<double>* seen_;
};

TEST(Agents, ADrivenAgvHeldByItsSafetyStopIsToldItStands) {
  // The other AGV starts facing the standing ego, 0.9 m between their
  // centres: its protective field at 0.5 m/s reaches 0.7 m from its centre,
  // the ego's front face lies 0.6 m from it.
  auto sc = sim::parse_scenario(kAisle + "agvs:\n  - {start: {x: 1.9, y: 0, theta: 3.14159265}, path: [[1.9, 0], [0, 0]], speed: 0.5, planner: self}\n");
  ASSERT_TRUE(sc.ok()) << sc.status().to_string();
  auto env = sim::Environment::create(*sc, {});
  ASSERT_TRUE(env.ok()) << env.status().to_string();
  std::vector<double> seen;
  const PolicyFactory always = [&]() -> Result<std::unique_ptr<policies::Policy>> { return std::unique_ptr<policies::Policy>(std::make_unique<AlwaysDrive>(&seen)); };
  ASSERT_TRUE(attach_agent_drivers(*env, *sc, nullptr, &always).ok());
  const Vec2 start = env->other_agvs()[0].pose.position();
  for (int i = 0; i < 10; ++i) env->step(0.0, 0.0);
  EXPECT_LT(norm(env->other_agvs()[0].pose.position() - start), 1e-9) << "the field holds it";
  ASSERT_EQ(seen.size(), 10u);
  for (double v : seen) EXPECT_EQ(v, 0.0) << "it commanded 0.5 m/s every step and drove none";
}

TEST(Agents, TheDynamicSuitesHaveWhatTheySay) {
  auto reactive = make_suite("random-dynamic", 40, 1);
  auto blind = make_suite("random-dynamic-blind", 40, 1);
  auto multi = make_suite("multi-agv", 30, 1);
  ASSERT_TRUE(reactive.ok() && blind.ok() && multi.ok());
  int crossing = 0, reacting = 0;
  for (const sim::Scenario& sc : *reactive) {
    ASSERT_EQ(sc.agvs.size(), 1u);
    reacting += sc.agvs[0].planner == "tentacle-rule" || sc.agvs[0].planner == "drl";
    for (const sim::ObstacleSpec& o : sc.obstacles) crossing += o.radius == 0.3 && !o.motion.waypoints.empty();
  }
  EXPECT_EQ(reacting, 40);
  EXPECT_GT(crossing, 10);
  EXPECT_LT(crossing, 30);
  for (const sim::Scenario& sc : *blind) EXPECT_EQ(sc.agvs.at(0).planner, "blind");
  int same_way = 0, agvs = 0;
  for (std::size_t i = 0; i < multi->size(); ++i) {
    const sim::Scenario& sc = (*multi)[i];
    EXPECT_LE(sc.agvs.size(), 1 + i % 3) << "2-4 AGVs with the ego";
    EXPECT_GE(sc.agvs.size(), 1u);
    agvs += static_cast<int>(sc.agvs.size());
    for (const sim::AgvSpec& a : sc.agvs) {
      EXPECT_EQ(a.planner, "self");
      same_way += std::cos(a.start.theta - sc.start.theta) > 0;
    }
  }
  EXPECT_GE(agvs, 57) << "of 60: an AGV is left out only where it finds no room to start";
  EXPECT_GT(same_way, 5) << "both directions";
  EXPECT_LT(same_way, 55);
}

}  // namespace
}  // namespace agv::eval
