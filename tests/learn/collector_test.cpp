// The collector: with env.shield the ego's actions pass the vehicle's safety
// shield before the simulator, while the replay keeps what the policy chose.
#include "learn/collector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace agv::learn {
namespace {

// Keeps the actions and how transitions ended.
class RecordingSink : public TransitionSink {
 public:
  void insert(const Transition& t) override {
    actions.emplace_back(t.a.begin(), t.a.end());
    rewards.push_back(t.r);
    terminals += t.terminal;
  }
  std::vector<std::vector<float>> actions;
  std::vector<float> rewards;
  int terminals = 0;
};

struct Collected {
  std::map<sim::Outcome, int> outcomes;
  RecordingSink sink;
};

// 600 steps of 4 straight aisles with 1-3 obstacles, the actor always on the
// middle tentacle at cruise speed: straight into whatever stands ahead.
Collected collect_straight_ahead(double shield_share, double shield_cost = 0.0) {
  sim::RandomScenarioConfig rc;
  rc.curve_probability = 0.0;
  sim::EnvConfig env;
  env.reward.shield_cost = shield_cost;
  Collector c(4, {{1.0, rc, {}}}, env, ActionDecodeConfig{}, 11, shield_share);
  const std::vector<float> ahead{0.0f, 0.0f, 0.0f, -1.0f};
  const Collector::Actor actor = [&](const Matrix&, Matrix& out) {
    for (Eigen::Index col = 0; col < out.cols(); ++col)
      for (Eigen::Index row = 0; row < out.rows(); ++row) out(row, col) = ahead[static_cast<std::size_t>(row)];
  };
  Collected got;
  std::vector<EpisodeResult> finished;
  for (int i = 0; i < 600; ++i) c.step(&actor, 0.0, got.sink, finished);
  for (const EpisodeResult& e : finished) ++got.outcomes[e.outcome];
  return got;
}

TEST(Collector, WithTheShieldTheEgoDrivesAsAVehicleDoes) {
  const Collected off = collect_straight_ahead(0.0);
  const Collected on = collect_straight_ahead(1.0);
  EXPECT_GT(off.outcomes.count(sim::Outcome::collision) ? off.outcomes.at(sim::Outcome::collision) : 0, 3)
      << "without the shield, straight ahead meets the obstacles";
  EXPECT_EQ(on.outcomes.count(sim::Outcome::collision), 0u) << "the shield turns or stops the AGV before any obstacle";
  EXPECT_EQ(on.outcomes.count(sim::Outcome::edge), 0u) << "and never onto an aisle edge";
  EXPECT_EQ(on.sink.terminals, 0);
  EXPECT_GT(on.outcomes.count(sim::Outcome::success) ? on.outcomes.at(sim::Outcome::success) : 0, 3)
      << "the shield's tentacles take it past the obstacles";
  // The replay learns what the policy proposed, not what the shield made of it.
  ASSERT_EQ(on.sink.actions.size(), 600u * 4u);
  for (const std::vector<float>& a : on.sink.actions) EXPECT_EQ(a, (std::vector<float>{0.0f, 0.0f, 0.0f, -1.0f}));
  // r^s: every step the shield changed the action costs shield_cost, the rest is the same.
  const Collected priced = collect_straight_ahead(1.0, 0.5);
  ASSERT_EQ(priced.sink.rewards.size(), on.sink.rewards.size());
  int interventions = 0;
  for (std::size_t i = 0; i < on.sink.rewards.size(); ++i) {
    const float d = on.sink.rewards[i] - priced.sink.rewards[i];
    EXPECT_TRUE(d == 0.0f || std::abs(d - 0.5f) < 1e-6f) << i << ": " << d;
    interventions += d != 0.0f;
  }
  EXPECT_GT(interventions, 50) << "the shield turned the AGV round obstacles";
}

int count(const Collected& c, sim::Outcome o) { return c.outcomes.count(o) ? c.outcomes.at(o) : 0; }

// env.shield_share: some episodes drive through the shield and some do not,
// so contacts (which end an episode) still teach the policy to keep clear.
TEST(Collector, AShareOfTheEpisodesDrivesThroughTheShield) {
  const Collected off = collect_straight_ahead(0.0);
  const Collected half = collect_straight_ahead(0.5);
  EXPECT_GT(count(half, sim::Outcome::collision), 0) << "unshielded episodes meet the obstacles";
  EXPECT_GT(half.sink.terminals, 0);
  EXPECT_LT(count(half, sim::Outcome::collision), count(off, sim::Outcome::collision));
  EXPECT_GT(count(half, sim::Outcome::success), count(off, sim::Outcome::success)) << "shielded ones get past them";
  // Seeded: the same draw of shielded episodes every time.
  const Collected again = collect_straight_ahead(0.5);
  EXPECT_EQ(again.sink.rewards, half.sink.rewards);
}

}  // namespace
}  // namespace agv::learn
