// Hot-push of signed policy updates: the verifier on every kind of bad
// update, the model slot under concurrent swaps, and real Cyclone DDS
// participants on loopback (a random domain per test).
#include <gtest/gtest.h>
#include <onnx/onnx_pb.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <thread>

#include "agv/dds/policy_publisher.hpp"
#include "agv/model_contract.hpp"
#include "agv/dds/policy_subscriber.hpp"
#include "agv/dds/vehicle_status_reader.hpp"
#include "agv/model_self_test.hpp"
#include "export/actor_export.hpp"
#include "net/experience_link.hpp"

namespace agv::dds {
namespace {

// An actor that always picks tentacle k (straight-ahead family), so each
// model is recognizable by its decisions.
std::string actor_bytes(int k, std::int64_t version, float nan_at = 0.0f) {
  exporter::ActorExport a;
  std::vector<float> out(a.action.size());
  const TentacleFamily fam{0.5 * (a.action.r_min_lo + a.action.r_min_hi), 0.5 * (a.action.rho_lo + a.action.rho_hi), 15};
  encode_action(fam, k, false, a.action, out);
  exporter::DenseLayer L;
  L.weight = Eigen::MatrixXf::Zero(a.action.size(), a.spec.size());
  L.bias = Eigen::Map<Eigen::VectorXf>(out.data(), static_cast<Eigen::Index>(out.size()));
  L.activation = exporter::Activation::none;
  if (nan_at != 0.0f) L.weight(0, 0) = std::nanf("");
  a.layers = {L};
  a.model_version = version;
  exporter::MlpModel m;
  auto bytes = exporter::export_actor(a);
  if (nan_at == 0.0f) return *bytes;
  // export_actor computes a NaN golden pair; write the raw MLP instead.
  m.layers = a.layers;
  return *exporter::mlp_to_onnx(m);
}

std::unique_ptr<SlotEntry> entry_for(const std::string& bytes, std::uint64_t version) {
  auto model = CompiledModel::load_bytes(as_bytes(bytes));
  auto planner = Planner::create(*model, PlannerConfig{});
  return std::make_unique<SlotEntry>(SlotEntry{version, *model, std::move(planner).value(), 0});
}

struct Keys {
  std::shared_ptr<Ed25519Key> trusted = std::make_shared<Ed25519Key>(Ed25519Key::generate().value());
  Ed25519Key stranger = Ed25519Key::generate().value();
};

VerifierConfig verifier_for(const Keys& k) {
  VerifierConfig v;
  v.trusted.push_back(k.trusted);
  return v;
}

RejectReason rejection(const VerifyResult& r) {
  EXPECT_TRUE(std::holds_alternative<Rejection>(r)) << "expected a rejection";
  return std::holds_alternative<Rejection>(r) ? std::get<Rejection>(r).reason : RejectReason::invalid_model;
}

TEST(PolicyVerifier, AcceptsAGoodUpdate) {
  Keys k;
  const std::string bytes = actor_bytes(3, 2);
  auto msg = sign_policy("agv_actor", 2, as_bytes(bytes), *k.trusted, StateSpec{});
  ASSERT_TRUE(msg.ok());
  VerifyResult r = verify_policy(*msg, 1, verifier_for(k));
  ASSERT_TRUE(std::holds_alternative<std::unique_ptr<SlotEntry>>(r)) << to_string(std::get<Rejection>(r).reason);
  EXPECT_EQ(std::get<std::unique_ptr<SlotEntry>>(r)->model_version, 2u);
}

// A version past the bound, or a model that declares an unreadable one,
// would lock a vehicle out of every later update: both are refused.
TEST(PolicyVerifier, VersionsThatWouldLockAFleetOutAreRefused) {
  Keys k;
  const VerifierConfig v = verifier_for(k);
  const std::string bytes = actor_bytes(3, 5);
  const PolicyMessage huge = *sign_policy("agv_actor", kMaxModelVersion + 1, as_bytes(bytes), *k.trusted, StateSpec{});
  EXPECT_EQ(rejection(verify_policy(huge, 1, v)), RejectReason::bad_version);
  const PolicyMessage zero = *sign_policy("agv_actor", 0, as_bytes(bytes), *k.trusted, StateSpec{});
  EXPECT_EQ(rejection(verify_policy(zero, 0, v)), RejectReason::bad_version);
  const std::string minus_one = actor_bytes(3, -1);  // agv.model_version = "-1"
  const PolicyMessage declared = *sign_policy("agv_actor", 9, as_bytes(minus_one), *k.trusted, StateSpec{});
  EXPECT_EQ(rejection(verify_policy(declared, 1, v)), RejectReason::bad_version);
  EXPECT_FALSE(parse_model_version("9223372036854775808").ok());
  EXPECT_FALSE(parse_model_version("-1").ok());
  EXPECT_FALSE(parse_model_version("1e9").ok());
  EXPECT_EQ(*parse_model_version("9007199254740991"), kMaxModelVersion);
}

TEST(PolicyVerifier, RefusesEveryKindOfBadUpdate) {
  Keys k;
  const VerifierConfig v = verifier_for(k);
  const StateSpec spec;
  const std::string bytes = actor_bytes(3, 5);
  const PolicyMessage good = *sign_policy("agv_actor", 5, as_bytes(bytes), *k.trusted, spec);

  std::string tampered = bytes;
  tampered[tampered.size() / 2] ^= 0x20;
  PolicyMessage t = good;
  t.onnx = as_bytes(tampered);
  EXPECT_EQ(rejection(verify_policy(t, 1, v)), RejectReason::bad_hash);

  PolicyMessage rehashed = t;  // the attacker fixes the digest but cannot re-sign
  rehashed.header.digest = sha256(rehashed.onnx);
  EXPECT_EQ(rejection(verify_policy(rehashed, 1, v)), RejectReason::bad_signature);

  PolicyMessage unsigned_msg = good;
  unsigned_msg.header.key_id = "";
  unsigned_msg.signature = {};
  EXPECT_EQ(rejection(verify_policy(unsigned_msg, 1, v)), RejectReason::unsigned_or_unknown_key);

  const PolicyMessage by_stranger = *sign_policy("agv_actor", 5, as_bytes(bytes), k.stranger, spec);
  EXPECT_EQ(rejection(verify_policy(by_stranger, 1, v)), RejectReason::unsigned_or_unknown_key);

  PolicyMessage forged = by_stranger;  // claims the trusted key id
  forged.header.key_id = k.trusted->key_id();
  EXPECT_EQ(rejection(verify_policy(forged, 1, v)), RejectReason::bad_signature);

  EXPECT_EQ(rejection(verify_policy(good, 5, v)), RejectReason::downgrade);  // replay of the current version
  EXPECT_EQ(rejection(verify_policy(good, 9, v)), RejectReason::downgrade);

  StateSpec other;
  other.sectors = 16;
  const PolicyMessage wrong_spec = *sign_policy("agv_actor", 6, as_bytes(bytes), *k.trusted, other);
  EXPECT_EQ(rejection(verify_policy(wrong_spec, 1, v)), RejectReason::spec_mismatch);

  const std::string nan_bytes = actor_bytes(3, 7, 1.0f);
  const PolicyMessage nan = *sign_policy("agv_actor", 7, as_bytes(nan_bytes), *k.trusted, spec);
  EXPECT_EQ(rejection(verify_policy(nan, 1, v)), RejectReason::non_finite_weights);

  const std::string truncated = bytes.substr(0, bytes.size() / 3);
  const PolicyMessage cut = *sign_policy("agv_actor", 8, as_bytes(truncated), *k.trusted, spec);
  EXPECT_EQ(rejection(verify_policy(cut, 1, v)), RejectReason::invalid_model);

  // Signed and well-formed, but its golden pair does not reproduce.
  onnx::ModelProto p;
  ASSERT_TRUE(p.ParseFromString(bytes));
  for (auto& m : *p.mutable_metadata_props())
    if (m.key() == "agv.golden_logits") m.set_value("0.9,0.9,0.9,0.9");
  std::string bad_golden;
  p.SerializeToString(&bad_golden);
  const PolicyMessage golden = *sign_policy("agv_actor", 5, as_bytes(bad_golden), *k.trusted, spec);
  EXPECT_EQ(rejection(verify_policy(golden, 1, v)), RejectReason::self_test_failed);

  // Signed by the trusted key, and broken before signing: a huge finite
  // weight, or one flipped bit in a weight.
  for (const float changed : {3.4e38f, 0.0f}) {
    onnx::ModelProto q;
    ASSERT_TRUE(q.ParseFromString(bytes));
    float* w = reinterpret_cast<float*>(q.mutable_graph()->mutable_initializer(1)->mutable_raw_data()->data());  // fc0.bias
    if (changed != 0.0f) {
      w[1] = changed;
    } else {
      std::uint32_t b;
      std::memcpy(&b, &w[1], 4);
      b ^= 1u << 3;
      std::memcpy(&w[1], &b, 4);
    }
    std::string broken;
    q.SerializeToString(&broken);
    const PolicyMessage m = *sign_policy("agv_actor", 5, as_bytes(broken), *k.trusted, spec);
    EXPECT_EQ(rejection(verify_policy(m, 1, v)), RejectReason::self_test_failed) << changed;
  }

  // A header version that is not the model's own (a careless push, or a
  // replay of an old model under a new number).
  const PolicyMessage renumbered = *sign_policy("agv_actor", 9, as_bytes(bytes), *k.trusted, spec);
  EXPECT_EQ(rejection(verify_policy(renumbered, 1, v)), RejectReason::bad_version);

  VerifierConfig small = v;
  small.max_model_bytes = 100;
  EXPECT_EQ(rejection(verify_policy(good, 1, small)), RejectReason::too_large);
}

TEST(Ed25519, KeysRoundTripThroughPem) {
  const auto key = Ed25519Key::generate().value();
  const std::string prefix = ::testing::TempDir() + "/agv_key_" + std::to_string(getpid());
  ASSERT_TRUE(key.save(prefix + ".key", prefix + ".pub").ok());
  auto pub = Ed25519Key::load_public_pem(prefix + ".pub");
  auto priv = Ed25519Key::load_private_pem(prefix + ".key");
  ASSERT_TRUE(pub.ok() && priv.ok());
  EXPECT_EQ(pub->key_id(), key.key_id());
  EXPECT_EQ(pub->key_id().size(), 16u);
  const std::string msg = "hello";
  const Signature sig = *priv->sign(as_bytes(msg));
  EXPECT_TRUE(pub->verify(as_bytes(msg), sig));
  EXPECT_FALSE(pub->verify(as_bytes(std::string("hellp")), sig));
  EXPECT_FALSE(pub->sign(as_bytes(msg)).ok());  // a public key cannot sign
  EXPECT_FALSE(Ed25519Key::load_public_pem(prefix + ".key").ok());
  EXPECT_FALSE(Ed25519Key::load_private_pem("/etc/hostname").ok());
}

// Decisions in a tight loop while 100 models are swapped in: every decision
// must equal the decision of exactly one model (no torn reads), and retired
// models are reclaimed.
TEST(ModelSlot, NoTornDecisionsUnderHundredSwaps) {
  const std::vector<Vec2> pts{{0, 0}, {20, 0}};
  const GlobalPath path = *GlobalPath::create(pts, 2.0);
  std::vector<float> scan(StateSpec{}.laser.beams, std::numeric_limits<float>::infinity());
  // Tentacle k is what model k % 15 decides; its curvature identifies it.
  ModelSlot slot(entry_for(actor_bytes(0, 0), 0));
  std::vector<std::unique_ptr<SlotEntry>> pending;
  for (int v = 1; v <= 100; ++v) pending.push_back(entry_for(actor_bytes(v % 15, v), v));
  std::atomic<bool> done{false};
  std::atomic<long> decisions{0}, torn{0};
  std::thread control([&] {
    while (!done.load()) {
      SlotEntry* e = slot.acquire();
      const Decision d = e->planner.decide(scan, {2, 0, 0}, path, 0.5, -1);
      const int expected = static_cast<int>(e->model_version % 15);
      if (d.action.k != expected) torn.fetch_add(1);
      decisions.fetch_add(1);
    }
  });
  for (auto& p : pending) {
    slot.publish(std::move(p));
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    slot.reclaim();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  done.store(true);
  control.join();
  slot.reclaim();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_GT(decisions.load(), 100);
  EXPECT_EQ(slot.model_version(), 100u);
  EXPECT_LE(slot.retired(), 1u);  // all but possibly the last one freed
}

// --- real participants on loopback -------------------------------------------

struct DdsFixture : ::testing::Test {
  dds_domainid_t domain = 0;
  void SetUp() override {
    setenv("CYCLONEDDS_URI", "file://" AGV_PROTO_DIR "/cyclonedds-loopback.xml", 1);
    // Domains 1-100 (tests/CMakeLists.txt gives each DDS test its own range:
    // ctest runs them side by side).
    domain = static_cast<dds_domainid_t>(1 + (getpid() * 7 + ++counter * 13) % 100);
  }
  static inline int counter = 0;
};

struct EventLog {
  std::mutex mu;
  std::vector<PolicyEvent> events;
  void add(const PolicyEvent& e) {
    std::lock_guard<std::mutex> lock(mu);
    events.push_back(e);
  }
  bool wait_for(std::size_t n, double seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mu);
        if (events.size() >= n) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
};

// A vehicle on `domain` trusting `k`, starting on model version 0, logging
// every event; verified models are promoted at once (the wire is under test
// here; shadow and probation below).
struct Vehicle {
  ModelSlot slot{entry_for(actor_bytes(7, 0), 0)};  // straight ahead
  ModelRollout rollout;
  explicit Vehicle(const RolloutConfig& rc = {.shadow = {.decisions = 0}, .probation = {.decisions = 0}})
      : rollout(slot, slot.acquire()->model, 0, PlannerConfig{}, rc) {}
};

Result<std::unique_ptr<PolicySubscriber>> start_vehicle(dds_domainid_t domain, const Keys& k, Vehicle& v, EventLog& log) {
  SubscriberConfig sc;
  sc.domain = domain;
  sc.verifier = verifier_for(k);
  return PolicySubscriber::start(sc, v.rollout, [&log](const PolicyEvent& e) { log.add(e); });
}

TEST_F(DdsFixture, LateJoiningVehicleGetsTheNewestModelAndRefusesBadOnes) {
  Keys k;
  auto pub = PolicyPublisher::create(domain);
  ASSERT_TRUE(pub.ok()) << pub.status().to_string();
  const std::string v1 = actor_bytes(2, 1), v2 = actor_bytes(4, 2);
  ASSERT_TRUE(pub->publish("agv_actor", 1, as_bytes(v1), *k.trusted, StateSpec{}).ok());
  ASSERT_TRUE(pub->publish("agv_actor", 2, as_bytes(v2), *k.trusted, StateSpec{}).ok());

  // The vehicle starts after both were written: transient-local, keep-last 1.
  Vehicle vehicle;
  ModelSlot& slot = vehicle.slot;
  EventLog log;
  auto sub = start_vehicle(domain, k, vehicle, log);
  ASSERT_TRUE(sub.ok()) << sub.status().to_string();
  ASSERT_TRUE(log.wait_for(1, 10.0)) << "no model arrived";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(log.events.size(), 1u);
  EXPECT_EQ(log.events[0].kind, ModelEventKind::promoted);
  EXPECT_EQ(log.events[0].version, 2u);
  EXPECT_EQ(slot.model_version(), 2u);

  // A tampered update: refused with its reason, the vehicle keeps version 2.
  std::string tampered = actor_bytes(6, 3);
  PolicyMessage t = *sign_policy("agv_actor", 3, as_bytes(tampered), *k.trusted, StateSpec{});
  tampered[100] ^= 1;
  t.onnx = as_bytes(tampered);
  ASSERT_TRUE(pub->publish_raw(t).ok());
  ASSERT_TRUE(log.wait_for(2, 10.0));
  EXPECT_EQ(log.events[1].kind, ModelEventKind::rejected);
  EXPECT_EQ(log.events[1].reason, RejectReason::bad_hash);
  // A downgrade.
  ASSERT_TRUE(pub->publish("agv_actor", 1, as_bytes(v1), *k.trusted, StateSpec{}).ok());
  ASSERT_TRUE(log.wait_for(3, 10.0));
  EXPECT_EQ(log.events[2].reason, RejectReason::downgrade);
  EXPECT_EQ(slot.model_version(), 2u);
  EXPECT_EQ((*sub)->rejected(), 2u);

  // The trainer restarts (a new participant): vehicles carry on and take its next model.
  pub = Status{StatusCode::internal, "gone"};
  auto restarted = PolicyPublisher::create(domain);
  ASSERT_TRUE(restarted.ok());
  ASSERT_TRUE(restarted->publish("agv_actor", 4, as_bytes(actor_bytes(8, 4)), *k.trusted, StateSpec{}).ok());
  ASSERT_TRUE(log.wait_for(4, 10.0));
  EXPECT_EQ(log.events[3].kind, ModelEventKind::promoted);
  EXPECT_EQ(slot.model_version(), 4u);
}

TEST_F(DdsFixture, UnsignedAndWrongSpecUpdatesOverTheWire) {
  Keys k;
  auto pub = PolicyPublisher::create(domain);
  ASSERT_TRUE(pub.ok());
  Vehicle vehicle;
  ModelSlot& slot = vehicle.slot;
  EventLog log;
  auto sub = start_vehicle(domain, k, vehicle, log);
  ASSERT_TRUE(sub.ok());
  ASSERT_TRUE(pub->wait_for_readers(1, 10.0));
  ASSERT_TRUE(pub->publish("agv_actor", 5, as_bytes(actor_bytes(1, 5)), k.stranger, StateSpec{}).ok());
  ASSERT_TRUE(log.wait_for(1, 10.0));
  StateSpec other;
  other.lookahead = 2.0;
  ASSERT_TRUE(pub->publish("agv_actor", 6, as_bytes(actor_bytes(1, 6)), *k.trusted, other).ok());
  ASSERT_TRUE(log.wait_for(2, 10.0));
  EXPECT_EQ(log.events[0].reason, RejectReason::unsigned_or_unknown_key);
  EXPECT_EQ(log.events[1].reason, RejectReason::spec_mismatch);
  EXPECT_EQ(slot.model_version(), 0u);
}


// --- shadow, promotion, rollback ---------------------------------------------

// Live states as the control thread builds them: a straight 2 m aisle, an
// empty scan, the AGV at x from 1 m on, on the path.
std::vector<std::vector<float>> straight_aisle_states(int count) {
  Planner planner = std::move(Planner::create(*CompiledModel::load_bytes(as_bytes(actor_bytes(7, 1))), PlannerConfig{})).value();
  const std::vector<Vec2> pts{{0, 0}, {40, 0}};
  const GlobalPath path = *GlobalPath::create(pts, 2.0);
  planner.prepare(path);
  std::vector<float> scan(planner.config().spec.laser.beams, std::numeric_limits<float>::infinity());
  std::vector<std::vector<float>> states;
  for (int i = 0; i < count; ++i) {
    (void)planner.decide(scan, Pose2{1.0 + 0.05 * i, 0.02 * std::sin(i), 0.0}, path, 0.5, -1.0);
    states.emplace_back(planner.last_state().begin(), planner.last_state().end());
  }
  return states;
}

struct RolloutLog {
  std::vector<RolloutEvent> events;
  ModelEventKind last() const { return events.empty() ? ModelEventKind::rejected : events.back().kind; }
};

// Drives `n` decisions into the rollout (as the control thread would) and polls it.
void drive(ModelRollout& r, const std::vector<std::vector<float>>& states, int n, bool intervened = false, bool stop = false) {
  for (int i = 0; i < n; ++i) {
    Decision d;
    d.stop = stop;
    d.shield_intervened = intervened;
    r.observe(d, states[static_cast<std::size_t>(i) % states.size()], false);
    if (i % 16 == 15) r.poll();
  }
  r.poll();
}

TEST(ModelRollout, AGoodModelIsPromotedAfterItsShadowTrial) {
  const auto states = straight_aisle_states(60);
  ModelSlot slot(entry_for(actor_bytes(7, 1), 1));
  ModelRollout r(slot, slot.acquire()->model, 1, PlannerConfig{}, {});
  RolloutLog log;
  r.set_listener([&](const RolloutEvent& e) { log.events.push_back(e); });
  r.offer(entry_for(actor_bytes(7, 2), 2));  // drives like the active one
  EXPECT_EQ(log.last(), ModelEventKind::shadow);
  EXPECT_EQ(r.shadow_version(), 2u);
  EXPECT_EQ(slot.model_version(), 1u) << "in shadow, not driving";
  drive(r, states, 10);
  EXPECT_EQ(slot.model_version(), 1u) << "promoted before its trial ended";
  drive(r, states, 40);
  ASSERT_EQ(log.last(), ModelEventKind::promoted);
  EXPECT_EQ(log.events.back().shadow.decisions, ShadowConfig{}.decisions);
  EXPECT_EQ(slot.model_version(), 2u);
  EXPECT_EQ(r.shadow_version(), 0u);
}

// The case: a model that always takes the hardest left tentacle,
// with a consistent golden set, passes every static check; shadow refuses it.
TEST(ModelRollout, AnAlwaysHardLeftModelIsRefusedFromShadow) {
  const auto states = straight_aisle_states(60);
  ModelSlot slot(entry_for(actor_bytes(7, 1), 1));
  ModelRollout r(slot, slot.acquire()->model, 1, PlannerConfig{}, {});
  RolloutLog log;
  r.set_listener([&](const RolloutEvent& e) { log.events.push_back(e); });
  const std::string hard_left = actor_bytes(0, 2);
  ASSERT_TRUE(run_model_self_test(*CompiledModel::load_bytes(as_bytes(hard_left))).ok()) << "it passes the static checks";
  r.offer(entry_for(hard_left, 2));
  drive(r, states, 60);
  ASSERT_EQ(log.last(), ModelEventKind::refused);
  EXPECT_NE(log.events.back().detail.find("leave the path"), std::string::npos) << log.events.back().detail;
  EXPECT_EQ(log.events.back().shadow.candidate_off_path, ShadowConfig{}.decisions);
  EXPECT_EQ(slot.model_version(), 1u);
  EXPECT_EQ(r.refused(), 1u);
  EXPECT_EQ(r.highest_version(), 2u) << "a refused version is never taken again";
}

TEST(ModelRollout, ADegradedModelIsRolledBackAfterPromotion) {
  const auto states = straight_aisle_states(60);
  ModelSlot slot(entry_for(actor_bytes(7, 1), 1));
  RolloutConfig rc;
  rc.probation.decisions = 100;
  ModelRollout r(slot, slot.acquire()->model, 1, PlannerConfig{}, rc);
  RolloutLog log;
  r.set_listener([&](const RolloutEvent& e) { log.events.push_back(e); });
  drive(r, states, 200);  // the first model: no interventions
  r.offer(entry_for(actor_bytes(7, 2), 2));
  drive(r, states, 40);
  ASSERT_EQ(log.last(), ModelEventKind::promoted);
  ASSERT_EQ(slot.model_version(), 2u);
  drive(r, states, 100, /*intervened=*/true);  // the new one needs the shield every time
  ASSERT_EQ(log.last(), ModelEventKind::rolled_back);
  EXPECT_EQ(log.events.back().version, 2u);
  EXPECT_EQ(log.events.back().active_version, 1u);
  EXPECT_NE(log.events.back().detail.find("shield interventions"), std::string::npos) << log.events.back().detail;
  EXPECT_EQ(slot.model_version(), 1u);
  EXPECT_EQ(r.rolled_back(), 1u);
  // A good model after it is promoted and stays.
  r.offer(entry_for(actor_bytes(7, 3), 3));
  drive(r, states, 40);
  drive(r, states, 150);
  EXPECT_EQ(slot.model_version(), 3u);
  EXPECT_EQ(r.rolled_back(), 1u);
}

TEST(ModelRollout, AContactDuringProbationRollsBackAtOnce) {
  const auto states = straight_aisle_states(10);
  ModelSlot slot(entry_for(actor_bytes(7, 1), 1));
  ModelRollout r(slot, slot.acquire()->model, 1, PlannerConfig{}, {.shadow = {.decisions = 0}, .probation = {}});
  drive(r, states, 100);
  r.offer(entry_for(actor_bytes(7, 2), 2));
  ASSERT_EQ(slot.model_version(), 2u);
  r.observe(Decision{}, states[0], /*contact=*/true);
  r.poll();
  EXPECT_EQ(slot.model_version(), 1u);
}

// Over the wire: a vehicle with shadow mode on, a trainer that pushes a
// hard-left model, then a good one; the vehicle status says what happened.
TEST_F(DdsFixture, ShadowModeOverTheWireRefusesPromotesAndRollsBack) {
  Keys k;
  auto pub = PolicyPublisher::create(domain);
  ASSERT_TRUE(pub.ok());
  Vehicle vehicle(RolloutConfig{.shadow = {}, .probation = {.decisions = 100}});
  EventLog log;
  auto sub = start_vehicle(domain, k, vehicle, log);
  ASSERT_TRUE(sub.ok());
  ASSERT_TRUE(pub->wait_for_readers(1, 10.0));
  std::atomic<bool> stop{false}, degraded{false};
  const auto states = straight_aisle_states(60);
  std::thread control([&] {  // the control thread: a decision every 2 ms
    for (std::size_t i = 0; !stop.load(); ++i) {
      (void)vehicle.slot.acquire();
      Decision d;
      d.shield_intervened = degraded.load();
      vehicle.rollout.observe(d, states[i % states.size()], false);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  ASSERT_TRUE(pub->publish("agv_actor", 2, as_bytes(actor_bytes(0, 2)), *k.trusted, StateSpec{}).ok());
  ASSERT_TRUE(log.wait_for(2, 10.0));  // shadow, refused
  ASSERT_TRUE(pub->publish("agv_actor", 3, as_bytes(actor_bytes(7, 3)), *k.trusted, StateSpec{}).ok());
  ASSERT_TRUE(log.wait_for(4, 10.0));  // shadow, promoted
  degraded.store(true);                 // version 3 now needs the shield at every decision
  ASSERT_TRUE(log.wait_for(5, 10.0));  // rolled back
  stop.store(true);
  control.join();
  // What the fleet sees on agv/vehicle.
  auto statuses = VehicleStatusReader::open(domain);
  ASSERT_TRUE(statuses.ok());
  VehicleStatus seen;
  for (int i = 0; i < 200 && seen.rolled_back == 0; ++i) {
    if (statuses->poll().count("vehicle")) seen = statuses->poll().at("vehicle");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(seen.rolled_back, 1u);
  EXPECT_EQ(seen.refused, 1u);
  EXPECT_EQ(seen.promoted, 1u);
  EXPECT_EQ(seen.model_version, 0u) << "back on the model it started with";
  EXPECT_EQ(seen.last_event, "model_rolled_back");
  EXPECT_EQ(seen.last_reason, "probation");
  std::lock_guard<std::mutex> lock(log.mu);
  EXPECT_EQ(log.events[0].kind, ModelEventKind::shadow);
  EXPECT_EQ(log.events[1].kind, ModelEventKind::refused);
  EXPECT_EQ(log.events[1].version, 2u);
  EXPECT_EQ(log.events[2].kind, ModelEventKind::shadow);
  EXPECT_EQ(log.events[3].kind, ModelEventKind::promoted);
  EXPECT_EQ(log.events[4].kind, ModelEventKind::rolled_back);
  EXPECT_EQ(log.events[4].version, 3u);
  EXPECT_EQ(vehicle.slot.model_version(), 0u);
  EXPECT_EQ(vehicle.rollout.refused(), 1u);
}

// Remote experience over the wire: a trusted worker's batches are inserted;
// the same worker flooding is dropped, and a stranger's are never inserted.
TEST_F(DdsFixture, RemoteExperienceIsAuthenticatedAndAFloodingWorkerIsDropped) {
  const int S = StateSpec{}.size(), A = ActionDecodeConfig{}.size();
  auto trusted = std::make_shared<Ed25519Key>(Ed25519Key::generate().value());
  auto stranger = std::make_shared<const Ed25519Key>(Ed25519Key::generate().value());
  net::ExperienceLimits limits;
  limits.layout = {S, A};
  limits.reward = sim::reward_bounds({});
  limits.trusted = {trusted};
  limits.max_rows_per_second = 200;  // a flood is 400 rows within 2 s
  std::atomic<std::uint64_t> inserted{0};
  auto sub = net::ExperienceSubscriber::start(domain, limits, [](std::uint32_t) { return true; },
                                              [&](std::span<const float>, std::uint32_t n) { inserted.fetch_add(n); });
  ASSERT_TRUE(sub.ok()) << sub.status().to_string();
  auto good = net::ExperiencePublisher::create(domain, "good", S, A, 50, trusted);
  auto other = net::ExperiencePublisher::create(domain, "other", S, A, 50, stranger);
  ASSERT_TRUE(good.ok() && other.ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // discovery
  std::vector<float> s(S, 0.5f), a(A, 0.1f);
  const learn::Transition t{s, a, 1.0f, s, false};
  auto send = [&](net::ExperiencePublisher& p, int batches) {
    for (int i = 0; i < batches * 50; ++i) p.insert(t);
  };
  send(**good, 2);  // 100 rows: fine
  send(**other, 2);
  const auto settle = [&](auto done) {
    for (int i = 0; i < 200 && !done(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  };
  settle([&] { return (*sub)->workers().count("other") && inserted.load() >= 100; });
  EXPECT_EQ(inserted.load(), 100u);
  send(**good, 8);  // 400 more rows at once: a flood
  settle([&] { return (*sub)->workers().count("good") && (*sub)->workers().at("good").dropped; });
  const auto workers = (*sub)->workers();
  ASSERT_TRUE(workers.count("good") && workers.count("other"));
  EXPECT_TRUE(workers.at("good").dropped);
  EXPECT_NE(workers.at("good").why.find("flooding"), std::string::npos) << workers.at("good").why;
  EXPECT_LT(inserted.load(), 500u);
  EXPECT_TRUE(workers.at("other").dropped);
  EXPECT_EQ(workers.at("other").rows, 0u);
  EXPECT_NE(workers.at("other").why.find("unknown key"), std::string::npos) << workers.at("other").why;
}

}  // namespace
}  // namespace agv::dds
