// What the trainer lets in from remote workers: signed, well-formed,
// rate-limited; a worker that poisons or floods is dropped for good.
#include "net/experience_guard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace agv::net {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int S = 4, A = 2;

struct Fixture {
  std::shared_ptr<dds::Ed25519Key> worker = std::make_shared<dds::Ed25519Key>(dds::Ed25519Key::generate().value());
  dds::Ed25519Key stranger = dds::Ed25519Key::generate().value();
  ExperienceLimits limits() const {
    ExperienceLimits l;
    l.layout = {S, A};
    l.reward = sim::reward_bounds({});
    l.trusted = {worker};
    l.max_rows_per_second = 1000;
    return l;
  }
};

// `count` plausible rows.
std::vector<float> rows(int count) {
  const learn::TransitionLayout L{S, A};
  std::vector<float> data(static_cast<std::size_t>(count) * L.stride(), 0.5f);
  for (int i = 0; i < count; ++i) {
    data[i * L.stride() + L.reward()] = 1.2f;
    data[i * L.stride() + L.not_terminal()] = 1.0f;
  }
  return data;
}

BatchView signed_batch(const std::vector<float>& data, const dds::Ed25519Key& key, std::uint64_t seq, const std::string& id = "w1") {
  BatchView b{id, seq, 1, S, A, static_cast<std::uint32_t>(data.size() / learn::TransitionLayout{S, A}.stride()), data, key.key_id(), {}};
  b.signature = key.sign(dds::as_bytes(experience_signed_bytes(b))).value();
  return b;
}

const auto room = [](std::uint32_t) { return true; };

TEST(ExperienceGuard, ASignedWellFormedBatchIsInserted) {
  Fixture f;
  ExperienceGuard g(f.limits());
  const auto data = rows(8);
  EXPECT_EQ(g.admit(signed_batch(data, *f.worker, 1), room, Clock::now()), Admission::insert);
  EXPECT_EQ(g.workers().at("w1").rows, 8u);
  EXPECT_FALSE(g.workers().at("w1").dropped);
}

TEST(ExperienceGuard, EveryKindOfBadBatchIsRefusedAndItsWorkerDropped) {
  Fixture f;
  const learn::TransitionLayout L{S, A};
  struct Case {
    const char* name;
    std::function<void(std::vector<float>&)> poison;
    const char* why;
  };
  const Case cases[] = {
      {"nan", [](std::vector<float>& d) { d[3] = std::nanf(""); }, "non-finite"},
      {"action", [&](std::vector<float>& d) { d[L.action()] = 7.0f; }, "action outside [-1, 1]"},
      {"reward", [&](std::vector<float>& d) { d[L.reward()] = 1e6f; }, "outside the reward function's"},
      {"state", [&](std::vector<float>& d) { d[L.next_state()] = -50.0f; }, "state feature outside"},
      {"terminal", [&](std::vector<float>& d) { d[L.not_terminal()] = 0.5f; }, "not_terminal"},
  };
  for (const Case& c : cases) {
    ExperienceGuard g(f.limits());
    auto data = rows(4);
    c.poison(data);
    EXPECT_EQ(g.admit(signed_batch(data, *f.worker, 1), room, Clock::now()), Admission::refuse) << c.name;
    const WorkerRecord& w = g.workers().at("w1");
    EXPECT_TRUE(w.dropped) << c.name;
    EXPECT_NE(w.why.find(c.why), std::string::npos) << c.name << ": " << w.why;
    // Dropped for good: a good batch afterwards is refused too.
    EXPECT_EQ(g.admit(signed_batch(rows(4), *f.worker, 2), room, Clock::now()), Admission::refuse) << c.name;
    EXPECT_EQ(g.workers().at("w1").rows, 0u);
  }
}

TEST(ExperienceGuard, UnsignedForgedAndStrangersBatchesAreRefused) {
  Fixture f;
  const auto data = rows(4);
  {
    ExperienceGuard g(f.limits());
    BatchView b = signed_batch(data, *f.worker, 1);
    b.key_id.clear();
    EXPECT_EQ(g.admit(b, room, Clock::now()), Admission::refuse);
    EXPECT_NE(g.workers().at("w1").why.find("unsigned"), std::string::npos);
  }
  {
    ExperienceGuard g(f.limits());
    EXPECT_EQ(g.admit(signed_batch(data, f.stranger, 1), room, Clock::now()), Admission::refuse);
    EXPECT_NE(g.workers().at("w1").why.find("unknown key"), std::string::npos);
  }
  {
    ExperienceGuard g(f.limits());
    BatchView b = signed_batch(data, *f.worker, 1);
    std::vector<float> changed = data;
    changed[5] = 0.25f;  // a row changed after signing
    b.data = changed;
    EXPECT_EQ(g.admit(b, room, Clock::now()), Admission::refuse);
    EXPECT_NE(g.workers().at("w1").why.find("signature"), std::string::npos);
  }
  {
    ExperienceLimits open = f.limits();
    open.require_signature = false;  // DDS Security authenticates
    ExperienceGuard g(open);
    BatchView b = signed_batch(data, *f.worker, 1);
    b.key_id.clear();
    EXPECT_EQ(g.admit(b, room, Clock::now()), Admission::insert);
  }
}

TEST(ExperienceGuard, TheLearnersRateLimitThrottlesAndAFloodDropsTheWorker) {
  Fixture f;
  ExperienceGuard g(f.limits());
  const auto data = rows(100);
  bool learner_room = false;
  const auto t0 = Clock::now();
  EXPECT_EQ(g.admit(signed_batch(data, *f.worker, 1), [&](std::uint32_t) { return learner_room; }, t0), Admission::throttle);
  EXPECT_EQ(g.workers().at("w1").throttled, 1u);
  EXPECT_FALSE(g.workers().at("w1").dropped) << "throttled is not misbehaving";
  // 1000 rows/s allowed: 21 batches of 100 within 2 s is a flood.
  Admission last = Admission::insert;
  for (int i = 0; i < 21 && last != Admission::refuse; ++i)
    last = g.admit(signed_batch(data, *f.worker, 2 + i), room, t0 + std::chrono::milliseconds(50 * i));
  EXPECT_EQ(last, Admission::refuse);
  EXPECT_TRUE(g.workers().at("w1").dropped);
  EXPECT_NE(g.workers().at("w1").why.find("flooding"), std::string::npos);
  // Another worker is unaffected.
  EXPECT_EQ(g.admit(signed_batch(rows(4), *f.worker, 1, "w2"), room, t0), Admission::insert);
}

}  // namespace
}  // namespace agv::net
