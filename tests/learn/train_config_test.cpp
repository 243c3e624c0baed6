// env.mixture: kinds of training scenes drawn by weight, each inheriting the
// env keys it does not set.
#include "learn/train_config.hpp"

#include <gtest/gtest.h>

namespace agv::learn {
namespace {

// The config text is refused with an error that names `what`.
void expect_refused(const std::string& yaml, const std::string& what) {
  auto c = parse_train_config(yaml, "bad.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find(what), std::string::npos) << c.status().message();
}

const char* kMixture = R"(env:
  obstacles_max: 2
  crossing_probability: 0.2
  mixture:
    - {weight: 3}
    - {weight: 1, other_agvs: 2, other_agv_planners: [self], crossing_probability: 0}
)";

TEST(TrainConfig, AMixtureKindInheritsTheEnvKeysItDoesNotSet) {
  auto c = parse_train_config(kMixture, "mix.yaml");
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  const std::vector<SceneKind> kinds = c->scene_kinds();
  ASSERT_EQ(kinds.size(), 2u);
  EXPECT_DOUBLE_EQ(kinds[0].weight, 3.0);
  EXPECT_EQ(kinds[0].scenes.obstacles_max, 2);
  EXPECT_DOUBLE_EQ(kinds[0].scenes.crossing_probability, 0.2);
  EXPECT_EQ(kinds[0].scenes.other_agvs, 0);
  EXPECT_EQ(kinds[1].scenes.obstacles_max, 2);
  EXPECT_DOUBLE_EQ(kinds[1].scenes.crossing_probability, 0.0);
  EXPECT_EQ(kinds[1].scenes.other_agvs, 2);
  EXPECT_EQ(kinds[1].scenes.other_agv_planners, std::vector<std::string>{"self"});
}

// How narrow the gaps beside obstacles may be: a scene key like the others,
// refused where it leaves no room for the obstacle (0.5 aisle + r = 1.5 m).
TEST(TrainConfig, TheGapBesideObstaclesIsASceneKey) {
  auto c = parse_train_config("env:\n  min_gap: 0.7\n  mixture:\n    - {weight: 1}\n    - {weight: 1, min_gap: 0.5}\n", "gap.yaml");
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  ASSERT_EQ(c->scene_kinds().size(), 2u);
  EXPECT_DOUBLE_EQ(c->scene_kinds()[0].scenes.min_gap, 0.7);
  EXPECT_DOUBLE_EQ(c->scene_kinds()[1].scenes.min_gap, 0.5);
  expect_refused("env:\n  mixture:\n    - {weight: 1, min_gap: 1.6}\n", "min_gap must be positive and leave room for obstacles");
  expect_refused("env:\n  min_gap: 0\n", "env.min_gap'");
}

// A config names only what differs from default.yaml (shipped-model.yaml
// does): that holds while default.yaml is the built-in defaults.
TEST(TrainConfig, DefaultYamlIsTheBuiltInDefaultsAndTheShippedConfigNamesItsChanges) {
  auto file = load_train_config(std::string(AGV_SOURCE_DIR) + "/trainer/configs/default.yaml");
  auto builtin = parse_train_config("seed: 1\n", "builtin.yaml");
  ASSERT_TRUE(file.ok() && builtin.ok()) << file.status().to_string();
  EXPECT_EQ(file->describe(), builtin->describe());
  auto shipped = load_train_config(std::string(AGV_SOURCE_DIR) + "/trainer/configs/shipped-model.yaml");
  ASSERT_TRUE(shipped.ok()) << shipped.status().to_string();
  EXPECT_TRUE(shipped->shield);
  EXPECT_DOUBLE_EQ(shipped->reward.shield_cost, 0.5);
  const std::vector<SceneKind> kinds = shipped->scene_kinds();
  ASSERT_EQ(kinds.size(), 3u);
  EXPECT_EQ(kinds[1].scenes.other_agv_planners, std::vector<std::string>{"self"});
  EXPECT_DOUBLE_EQ(kinds[2].scenes.min_gap, 0.5);
}

TEST(TrainConfig, WithoutAMixtureEverySceneComesFromTheEnvKeys) {
  auto c = parse_train_config("env:\n  other_agvs: 1\n", "plain.yaml");
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c->scene_kinds().size(), 1u);
  EXPECT_EQ(c->scene_kinds()[0].scenes.other_agvs, 1);
}

TEST(TrainConfig, ABadMixtureEntryIsRefusedByName) {
  expect_refused("env:\n  mixture:\n    - {weight: 1, other_agv: 2}\n", "env.mixture[0].other_agv': unknown key");
  expect_refused("env:\n  mixture:\n    - {weight: 0}\n", "env.mixture[0].weight'");
  expect_refused("env:\n  mixture:\n    - {obstacles_min: 3, obstacles_max: 1}\n", "env.mixture[0].obstacles_max': is below env.mixture[0].obstacles_min");
  EXPECT_FALSE(parse_train_config("env:\n  mixture: []\n", "e.yaml").ok());
  EXPECT_FALSE(parse_train_config("env:\n  mixture: {weight: 1}\n", "m.yaml").ok());
}

TEST(TrainConfig, ValidationSuitesAreChosenByNameAndBelongToTheConfig) {
  auto all = parse_train_config("seed: 3\n", "all.yaml");
  ASSERT_TRUE(all.ok());
  EXPECT_TRUE(all->validation_suites.empty());  // every suite
  auto some = parse_train_config("seed: 3\nrun:\n  validation_suites: [random-static, crossing]\n", "some.yaml");
  ASSERT_TRUE(some.ok()) << some.status().to_string();
  EXPECT_EQ(some->validation_suites, (std::vector<std::string>{"random-static", "crossing"}));
  // A checkpoint of one refuses to resume under the other.
  EXPECT_NE(all->describe(), some->describe());
  expect_refused("run:\n  validation_suites: [random-statc]\n", "run.validation_suites");
  EXPECT_FALSE(parse_train_config("run:\n  validation_suites: []\n", "e.yaml").ok());
}

// What a checkpoint compares: another scene mix is another run.
TEST(TrainConfig, TheScenesBelongToTheConfig) {
  auto plain = parse_train_config("seed: 3\n", "p.yaml");
  auto moving = parse_train_config("seed: 3\nenv:\n  moving_probability: 0.5\n", "m.yaml");
  auto mixed = parse_train_config(kMixture, "mix.yaml");
  ASSERT_TRUE(plain.ok() && moving.ok() && mixed.ok());
  EXPECT_EQ(plain->describe().find("scenes="), std::string::npos);  // default scenes add nothing
  auto shipped = load_train_config(std::string(AGV_SOURCE_DIR) + "/trainer/configs/default.yaml");
  ASSERT_TRUE(shipped.ok()) << shipped.status().to_string();
  EXPECT_EQ(shipped->describe().find("scenes="), std::string::npos);  // so its runs' checkpoints still resume
  EXPECT_NE(plain->describe(), moving->describe());
  EXPECT_NE(moving->describe(), mixed->describe());
  auto narrow = parse_train_config("seed: 3\nenv:\n  min_gap: 0.5\n", "n.yaml");
  ASSERT_TRUE(narrow.ok());
  EXPECT_NE(plain->describe(), narrow->describe());
}

// env.shield: training through the vehicle's shield is another run; off, a
// checkpoint written before the key existed still resumes.
TEST(TrainConfig, TheLateralCostIsARewardKeyAndBelongsToTheConfig) {
  auto plain = parse_train_config("seed: 3\n", "p.yaml");
  auto zero = parse_train_config("seed: 3\nreward:\n  lateral_cost: 0\n", "z.yaml");
  auto priced = parse_train_config("seed: 3\nreward:\n  lateral_cost: 0.5\n", "l.yaml");
  ASSERT_TRUE(plain.ok() && zero.ok() && priced.ok()) << priced.status().to_string();
  EXPECT_DOUBLE_EQ(priced->reward.lateral_cost, 0.5);
  EXPECT_EQ(plain->describe(), zero->describe());  // a checkpoint of a run before the key resumes
  EXPECT_NE(plain->describe(), priced->describe());
  expect_refused("reward:\n  lateral_cost: -1\n", "reward.lateral_cost");
  expect_refused("reward:\n  lateral: 0.5\n", "unknown key");
}

TEST(TrainConfig, TheProductsPrecisionIsALearnerKeyAndBelongsToTheConfig) {
  auto plain = parse_train_config("seed: 3\n", "p.yaml");
  auto fp32 = parse_train_config("seed: 3\nlearner:\n  products: fp32\n", "f.yaml");
  auto bf16 = parse_train_config("seed: 3\nlearner:\n  products: bf16\n", "b.yaml");
  ASSERT_TRUE(plain.ok() && fp32.ok() && bf16.ok()) << bf16.status().to_string();
  EXPECT_EQ(plain->learner.products, Products::fp32);
  EXPECT_EQ(bf16->learner.products, Products::bf16);
  EXPECT_EQ(plain->describe(), fp32->describe());  // a checkpoint of a run before the key resumes
  EXPECT_NE(plain->describe(), bf16->describe());
  auto backward = parse_train_config("seed: 3\nlearner:\n  products: bf16-backward\n", "g.yaml");
  ASSERT_TRUE(backward.ok());
  EXPECT_EQ(backward->learner.products, Products::bf16_backward);
  EXPECT_NE(backward->describe(), bf16->describe());
  expect_refused("learner:\n  products: fp16\n", "learner.products");
}

TEST(TrainConfig, TrainingThroughTheShieldBelongsToTheConfig) {
  auto plain = parse_train_config("seed: 3\n", "p.yaml");
  auto shielded = parse_train_config("seed: 3\nenv:\n  shield: true\n", "s.yaml");
  auto off = parse_train_config("seed: 3\nenv:\n  shield: false\n", "o.yaml");
  ASSERT_TRUE(plain.ok() && shielded.ok() && off.ok()) << shielded.status().to_string();
  EXPECT_FALSE(plain->shield);
  EXPECT_TRUE(shielded->shield);
  EXPECT_EQ(plain->describe(), off->describe());
  EXPECT_NE(plain->describe(), shielded->describe());
  auto priced = parse_train_config("seed: 3\nenv:\n  shield: true\nreward:\n  shield_cost: 0.5\n", "c.yaml");
  ASSERT_TRUE(priced.ok()) << priced.status().to_string();
  EXPECT_DOUBLE_EQ(priced->reward.shield_cost, 0.5);
  EXPECT_NE(priced->describe(), shielded->describe());
  expect_refused("reward:\n  shield_cost: 0.5\n", "needs env.shield: true");
  expect_refused("env:\n  shield: yes please\n", "env.shield");
  // env.shield_share: a share of the episodes through the shield is another run again.
  auto half = parse_train_config("seed: 3\nenv:\n  shield: true\n  shield_share: 0.5\n", "h.yaml");
  auto all = parse_train_config("seed: 3\nenv:\n  shield: true\n  shield_share: 1\n", "a.yaml");
  ASSERT_TRUE(half.ok() && all.ok()) << half.status().to_string();
  EXPECT_DOUBLE_EQ(half->shielded_share(), 0.5);
  EXPECT_DOUBLE_EQ(plain->shielded_share(), 0.0);
  EXPECT_EQ(all->describe(), shielded->describe());  // every episode shielded is env.shield alone
  EXPECT_NE(half->describe(), shielded->describe());
  expect_refused("env:\n  shield_share: 0.5\n", "needs env.shield: true");
  expect_refused("env:\n  shield: true\n  shield_share: 1.5\n", "env.shield_share");
}

TEST(TrainConfig, EachKindIsDrawnInItsWeightsShare) {
  const std::vector<SceneKind> kinds{{3.0, {}, {}}, {1.0, {}, {}}};
  EXPECT_EQ(pick_scene_kind(kinds, 0.0), 0u);
  EXPECT_EQ(pick_scene_kind(kinds, 0.74), 0u);
  EXPECT_EQ(pick_scene_kind(kinds, 0.76), 1u);
  EXPECT_EQ(pick_scene_kind(kinds, 0.999999), 1u);
  EXPECT_EQ(pick_scene_kind({{1.0, {}, {}}}, 0.5), 0u);
}

}  // namespace
}  // namespace agv::learn
