// Self-play in training: another AGV whose planner is "self" drives with the
// actor the collector is stepping with, and a fixed model file is refused.
#include "learn/self_play.hpp"

#include <gtest/gtest.h>

#include "learn/collector.hpp"
#include "sim/scenario.hpp"

namespace agv::learn {
namespace {

const std::string kScene =
    "aisle_width: 2.0\npath: [[0, 0], [20, 0]]\nstart: {x: 1, y: 0.5}\n"
    "agvs:\n  - {start: {x: 12, y: -0.5, theta: 3.14159265}, path: [[12, -0.5], [0, -0.5]], speed: 0.5, planner: self}\n";

// How far the other AGV drives in 30 steps when the actor always says `a`.
double other_agv_travel(const std::vector<float>& a) {
  auto sc = sim::parse_scenario(kScene);
  EXPECT_TRUE(sc.ok()) << sc.status().to_string();
  auto env = sim::Environment::create(*sc, {});
  EXPECT_TRUE(env.ok());
  sim::Rng rng(1);
  auto current = std::make_shared<CurrentActor>(CurrentActor{nullptr, &rng});
  const Actor actor = [&](const Matrix& s, Matrix& out) {
    EXPECT_EQ(s.cols(), 1);
    for (Eigen::Index c = 0; c < out.cols(); ++c)
      for (Eigen::Index r = 0; r < out.rows(); ++r) out(r, c) = a[static_cast<std::size_t>(r)];
  };
  current->actor = &actor;
  EXPECT_TRUE(attach_training_drivers(*env, *sc, current, ActionDecodeConfig{}).ok());
  const Vec2 before = env->other_agvs()[0].pose.position();
  for (int i = 0; i < 30; ++i) env->step(0.0, 0.0);
  return norm(env->other_agvs()[0].pose.position() - before);
}

TEST(SelfPlay, TheOtherAgvDrivesWithTheCollectorsActor) {
  const double driving = other_agv_travel({0.0f, 0.0f, 0.0f, -1.0f});  // the middle tentacle, stop output low
  const double stopped = other_agv_travel({0.0f, 0.0f, 0.0f, 1.0f});   // stop
  EXPECT_GT(driving, 1.0) << "30 steps at 0.5 m/s along a clear aisle";
  EXPECT_LT(stopped, 1e-9) << "the actor said stop";
}

TEST(SelfPlay, AFixedModelIsForEvaluationOnly) {
  std::string yaml = kScene;
  yaml.replace(yaml.find("planner: self"), 13, "planner: drl");
  auto sc = sim::parse_scenario(yaml);
  ASSERT_TRUE(sc.ok());
  auto env = sim::Environment::create(*sc, {});
  ASSERT_TRUE(env.ok());
  sim::Rng rng(1);
  const Status s = attach_training_drivers(*env, *sc, std::make_shared<CurrentActor>(CurrentActor{nullptr, &rng}), ActionDecodeConfig{});
  EXPECT_EQ(s.code(), StatusCode::invalid_argument);
  EXPECT_NE(s.message().find("'drl'"), std::string::npos) << s.message();
}

TEST(SelfPlay, ACollectorWithSelfPlayAgvsIsRepeatable) {
  sim::RandomScenarioConfig rc;
  rc.other_agvs = 2;
  rc.other_agv_planners = {"self", "tentacle-rule"};
  auto run = [&] {
    Collector c(2, {{1.0, rc, {}}}, sim::EnvConfig{}, ActionDecodeConfig{}, 7);
    ReplayBuffer replay(1000, sim::state_spec_for(sim::EnvConfig{}).size(), ActionDecodeConfig{}.size());
    std::vector<EpisodeResult> finished;
    for (int i = 0; i < 200; ++i) c.step(nullptr, 0.3, replay, finished);  // warm-up: random actions for the ego and self-play AGVs
    double total = 0.0;
    for (const EpisodeResult& e : finished) total += e.reward;
    return std::pair{finished.size(), total};
  };
  const auto a = run(), b = run();
  EXPECT_GT(a.first, 0u);
  EXPECT_EQ(a.first, b.first);
  EXPECT_DOUBLE_EQ(a.second, b.second);
}

}  // namespace
}  // namespace agv::learn
