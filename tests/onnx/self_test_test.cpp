// The self-test a model passes before it drives, against the ways a model
// from a trusted key can still be wrong (issue: "a bad model signed by a
// trusted key gets onto vehicles").
#include "agv/model_self_test.hpp"

#include <gtest/gtest.h>
#include <onnx/onnx_pb.h>

#include <cmath>
#include <cstring>
#include <random>

#include "agv/model_contract.hpp"
#include "agv/planner.hpp"
#include "export/actor_export.hpp"
#include "export/golden_set.hpp"

namespace agv {
namespace {

std::span<const std::uint8_t> as_bytes(const std::string& s) { return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}; }

// A 52-128-128-4 actor with random weights of a trained net's scale, and a
// last-layer bias large enough that most outputs saturate (as the first
// shipped model's golden output did: 1, 0.99998, 0.28, -1).
exporter::ActorExport random_actor(std::uint64_t seed) {
  PlannerConfig cfg;
  exporter::ActorExport a;
  a.spec = cfg.spec;
  a.action = cfg.action;
  std::mt19937_64 rng(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const int sizes[] = {cfg.spec.size(), 128, 128, cfg.action.size()};
  for (int l = 0; l < 3; ++l) {
    exporter::DenseLayer L;
    L.weight.resize(sizes[l + 1], sizes[l]);
    L.bias.resize(sizes[l + 1]);
    const double scale = 1.0 / std::sqrt(sizes[l]);
    for (Eigen::Index i = 0; i < L.weight.size(); ++i) L.weight.data()[i] = static_cast<float>(uniform(-2, 2) * scale);
    for (Eigen::Index i = 0; i < L.bias.size(); ++i) L.bias(i) = static_cast<float>(uniform(-0.5, 0.5));
    L.activation = l < 2 ? exporter::Activation::relu : exporter::Activation::tanh;
    a.layers.push_back(L);
  }
  a.layers[2].bias(0) = 6.0f, a.layers[2].bias(3) = -6.0f;
  return a;
}

ModelResult load(const std::string& bytes) { return CompiledModel::load_bytes(as_bytes(bytes)); }

// The exported bytes with one change to the ModelProto.
template <typename Edit>
std::string edited(const std::string& bytes, Edit edit) {
  onnx::ModelProto p;
  EXPECT_TRUE(p.ParseFromString(bytes));
  edit(p);
  std::string out;
  p.SerializeToString(&out);
  return out;
}

float& weight(onnx::ModelProto& p, const std::string& name, int index) {
  for (auto& t : *p.mutable_graph()->mutable_initializer())
    if (t.name() == name) return reinterpret_cast<float*>(t.mutable_raw_data()->data())[index];
  ADD_FAILURE() << "no initializer " << name;
  static float none = 0;
  return none;
}

void set_metadata(onnx::ModelProto& p, const std::string& key, const std::string& value) {
  for (auto& m : *p.mutable_metadata_props())
    if (m.key() == key) m.set_value(value);
}

// A first-layer unit that no golden state activates would hide its weights:
// the hidden unit of the 3.4e38 attack. Find one that is off for golden state 0.
int unit_off_for_first_golden_state(const exporter::ActorExport& a, const CompiledModel& m) {
  auto states = parse_floats(m.metadata().at(metadata_keys::golden_states));
  const Eigen::Map<const Eigen::VectorXf> x(states->data(), a.spec.size());
  const Eigen::VectorXf h = a.layers[0].weight * x + a.layers[0].bias;
  for (int u = 0; u < h.size(); ++u)
    if (h(u) <= 0) return u;
  return 0;
}

TEST(SelfTest, AnExportPassesWithAGoldenSetThatCoversTheNetwork) {
  const exporter::ActorExport a = random_actor(1);
  auto m = load(*exporter::export_actor(a));
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  auto r = run_model_self_test(*m);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_GE(r->golden_pairs, exporter::kMinGoldenPairs);
  EXPECT_LE(r->golden_pairs, exporter::kMaxGoldenPairs);
  EXPECT_LE(r->worst_error, 1e-5);
  EXPECT_NE((*m)->metadata().at(metadata_keys::golden_uncovered_units).find(" of 256"), std::string::npos);
}

// Every hidden unit that any candidate state activates is active in some
// golden pair: a weight no golden state reaches is a weight nothing checks.
TEST(SelfTest, TheGoldenSetActivatesEveryUnitTheCandidatesReach) {
  const exporter::ActorExport a = random_actor(1);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  Eigen::MatrixXf candidates(a.spec.size(), 2000);
  for (Eigen::Index i = 0; i < candidates.size(); ++i) candidates.data()[i] = u01(rng);
  const exporter::GoldenSet g = exporter::select_golden_set(a.layers, candidates);
  ASSERT_GE(g.states.cols(), exporter::kMinGoldenPairs);
  auto active = [&](const Eigen::MatrixXf& states) {
    Eigen::ArrayXi hits = Eigen::ArrayXi::Zero(256);
    for (Eigen::Index j = 0; j < states.cols(); ++j) {
      Eigen::VectorXf h1 = (a.layers[0].weight * states.col(j) + a.layers[0].bias).cwiseMax(0.0f);
      Eigen::VectorXf h2 = (a.layers[1].weight * h1 + a.layers[1].bias).cwiseMax(0.0f);
      for (int k = 0; k < 128; ++k) hits(k) += h1(k) > 0, hits(128 + k) += h2(k) > 0;
    }
    return hits;
  };
  const Eigen::ArrayXi by_candidates = active(candidates), by_golden = active(g.states);
  int reachable = 0;
  for (int k = 0; k < 256; ++k) {
    reachable += by_candidates(k) > 0;
    if (by_candidates(k) > 0) {
      EXPECT_GT(by_golden(k), 0) << "unit " << k << " is reached by a candidate but by no golden state";
    }
  }
  EXPECT_LE(g.uncovered, 256 - reachable);  // the synthetic states may reach a few more
  EXPECT_GT(reachable, 200);
}

TEST(SelfTest, TheEngineReproducesTheTrainersLogitsBeforeTanh) {
  const exporter::ActorExport a = random_actor(2);
  auto m = load(*exporter::export_actor(a));
  ASSERT_TRUE(m.ok());
  Session s(*m);
  Eigen::VectorXf x = Eigen::VectorXf::Constant(a.spec.size(), 0.3f);
  std::vector<float> logits(4), squashed(4);
  ASSERT_TRUE(s.run_unsquashed({x.data(), 52}, logits).ok());
  ASSERT_TRUE(s.run({x.data(), 52}, squashed).ok());
  const Eigen::VectorXf want = nn::forward(a.layers, x, false);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(logits[i], want(i), 1e-5);
    EXPECT_NEAR(std::tanh(logits[i]), squashed[i], 1e-6);
  }
  EXPECT_GT(std::abs(logits[0]), 3.0f) << "the test needs a saturated output";
}

// The first attack of the issue: a huge finite weight on a unit the single
// stored golden input never reached.
TEST(SelfTest, AHugeWeightOnAQuietUnitIsRefused) {
  const exporter::ActorExport a = random_actor(3);
  const std::string bytes = *exporter::export_actor(a);
  const int u = unit_off_for_first_golden_state(a, **load(bytes));
  // Into the file after export (as a corruption before signing would be).
  auto m = load(edited(bytes, [&](onnx::ModelProto& p) { weight(p, "fc1.weight", 5 * 128 + u) = 3.4e38f; }));
  ASSERT_TRUE(m.ok()) << "finite: the loader accepts it";
  auto r = run_model_self_test(*m);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().fault, ModelFault::self_test_failed);
  EXPECT_NE(r.error().message().find("parameter digest"), std::string::npos) << r.error().message();
  // With the digest forged to match, the model's own bound refuses it.
  auto forged = load(edited(bytes, [&](onnx::ModelProto& p) {
    weight(p, "fc1.weight", 5 * 128 + u) = 3.4e38f;
    auto tmp = *CompiledModel::load_bytes(as_bytes([&] { std::string s; p.SerializeToString(&s); return s; }()));
    set_metadata(p, metadata_keys::parameter_digest, hash_to_hex(tmp->parameter_digest()));
  }));
  auto rf = run_model_self_test(*forged);
  ASSERT_FALSE(rf.ok());
  EXPECT_EQ(rf.error().fault, ModelFault::out_of_range);
  // And exported consistently by a broken trainer: the vehicle's own limit.
  exporter::ActorExport huge = a;
  huge.layers[1].weight(5, u) = 3.4e38f;
  auto consistent = load(*exporter::export_actor(huge));
  ASSERT_TRUE(consistent.ok());
  auto rc = run_model_self_test(*consistent);
  ASSERT_FALSE(rc.ok());
  EXPECT_EQ(rc.error().fault, ModelFault::out_of_range);
  EXPECT_NE(rc.error().message().find("this vehicle's limit"), std::string::npos) << rc.error().message();
}

TEST(SelfTest, ASingleFlippedBitInAnyWeightIsRefused) {
  const exporter::ActorExport a = random_actor(4);
  const std::string bytes = *exporter::export_actor(a);
  for (const char* name : {"fc0.weight", "fc1.bias", "fc2.weight"}) {
    auto m = load(edited(bytes, [&](onnx::ModelProto& p) {
      float& w = weight(p, name, 7);
      std::uint32_t b;
      std::memcpy(&b, &w, 4);
      b ^= 1u;  // the lowest mantissa bit: a change of one part in 2^23
      std::memcpy(&w, &b, 4);
    }));
    ASSERT_TRUE(m.ok());
    auto r = run_model_self_test(*m);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_EQ(r.error().fault, ModelFault::self_test_failed) << name;
  }
}

// A weight changed and its digest forged: the golden set still sees it,
// before tanh, even where the output is saturated.
TEST(SelfTest, AChangedWeightBehindAForgedDigestFailsTheGoldenSet) {
  const exporter::ActorExport a = random_actor(5);
  const std::string bytes = *exporter::export_actor(a);
  for (int unit = 0; unit < 4; ++unit) {  // the weights into each output, the saturated ones too
    auto m = load(edited(bytes, [&](onnx::ModelProto& p) {
      // The example: 0.4175 -> 0.4170, a change of 5e-4, on every
      // input of this output (one of them comes from an active unit).
      for (int j = 0; j < 128; ++j) weight(p, "fc2.weight", unit * 128 + j) -= 5e-4f;
      std::string s;
      p.SerializeToString(&s);
      set_metadata(p, metadata_keys::parameter_digest, hash_to_hex((*CompiledModel::load_bytes(as_bytes(s)))->parameter_digest()));
    }));
    ASSERT_TRUE(m.ok());
    auto r = run_model_self_test(*m);
    ASSERT_FALSE(r.ok()) << "output " << unit;
    EXPECT_EQ(r.error().fault, ModelFault::self_test_failed);
    EXPECT_NE(r.error().message().find("golden pair"), std::string::npos) << r.error().message();
  }
}

TEST(SelfTest, AModelWithoutAGoldenSetOrDigestIsRefused) {
  const std::string bytes = *exporter::export_actor(random_actor(6));
  for (const char* key : {metadata_keys::golden_states, metadata_keys::parameter_digest, metadata_keys::max_abs_parameter}) {
    auto m = load(edited(bytes, [&](onnx::ModelProto& p) {
      auto* props = p.mutable_metadata_props();
      for (int i = 0; i < props->size(); ++i)
        if (props->Get(i).key() == key) props->DeleteSubrange(i, 1);
    }));
    auto r = run_model_self_test(*m);
    ASSERT_FALSE(r.ok()) << key;
    EXPECT_EQ(r.error().fault, ModelFault::self_test_failed);
    EXPECT_NE(r.error().message().find(key), std::string::npos) << r.error().message();
  }
  auto few = load(edited(bytes, [&](onnx::ModelProto& p) { set_metadata(p, metadata_keys::golden_pairs, "2"); }));
  EXPECT_FALSE(run_model_self_test(*few).ok());
}

}  // namespace
}  // namespace agv
