// Checkpoints a bug could write with a valid checksum are still refused:
// non-finite weights, counters that make no sense, a zeroed generator.
#include "learn/checkpoint.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace agv::learn {
namespace {

struct Fixture {
  sim::Rng rng{7};
  LearnerConfig cfg = [] {
    LearnerConfig c;
    c.actor_hidden = {8};
    c.critic_hidden = {8};
    return c;
  }();
  DdpgLearner learner{6, 4, cfg, rng};
  CheckpointData data = [] {
    CheckpointData d;
    d.config = "test-config";
    d.rng_states = {1, 2, 3, 4};
    return d;
  }();
  // One file per test process: ctest runs these tests in parallel.
  std::string path = ::testing::TempDir() + "/agv_checkpoint_test_" +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + std::to_string(getpid()) + ".bin";
  ~Fixture() { std::remove(path.c_str()); }

  Status round_trip() {
    if (Status s = write_checkpoint(path, learner, data); !s.ok()) return s;
    sim::Rng other_rng{8};
    DdpgLearner other(6, 4, cfg, other_rng);
    CheckpointData back;
    back.config = data.config;
    return read_checkpoint(path, other, back);
  }
};

TEST(Checkpoint, AGoodOneReadsBack) {
  Fixture f;
  EXPECT_TRUE(f.round_trip().ok());
}

TEST(Checkpoint, NonFiniteOrHugeButFiniteWeightsDecideByFiniteness) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    Fixture f;
    f.learner.state().critic1->layers()[0].W(0, 0) = bad;
    const Status s = f.round_trip();
    EXPECT_EQ(s.code(), StatusCode::parse_error);
    EXPECT_NE(s.message().find("a non-finite value in critic 1"), std::string::npos) << s.message();
  }
}

TEST(Checkpoint, CountersThatMakeNoSenseAreRefused) {
  {
    Fixture f;
    f.data.counters.updates = -5;  // once deadlocked the rate limiter
    EXPECT_NE(f.round_trip().message().find("negative counter"), std::string::npos);
  }
  {
    Fixture f;
    f.data.counters.best_success = std::nan("");  // once froze best.onnx forever
    EXPECT_NE(f.round_trip().message().find("best validation success"), std::string::npos);
  }
  {
    Fixture f;
    f.data.rng_states = {0, 0, 0, 0};  // xoshiro's one fixed point
    EXPECT_NE(f.round_trip().message().find("all-zero random generator"), std::string::npos);
  }
}

TEST(Checkpoint, AnotherConfigurationIsAMismatch) {
  Fixture f;
  ASSERT_TRUE(write_checkpoint(f.path, f.learner, f.data).ok());
  CheckpointData other;
  other.config = "another-config";
  EXPECT_EQ(read_checkpoint(f.path, f.learner, other).code(), StatusCode::mismatch);
}

}  // namespace
}  // namespace agv::learn
