#include "learn/replay_buffer.hpp"

#include <gtest/gtest.h>

#include <set>
#include <thread>

namespace agv::learn {
namespace {

void insert_marked(ReplayBuffer& rb, float mark) {
  const float s[3] = {mark, mark, mark}, a[2] = {mark, -mark}, s2[3] = {mark + 1, mark + 1, mark + 1};
  rb.insert({s, a, mark * 10, s2, static_cast<int>(mark) % 2 == 0});
}

TEST(ReplayBuffer, WrapsAtCapacityAndSamplesStoredRows) {
  ReplayBuffer rb(10, 3, 2);
  EXPECT_EQ(rb.bytes_per_transition(), (2 * 3 + 2 + 2) * sizeof(float));
  for (int i = 0; i < 25; ++i) insert_marked(rb, static_cast<float>(i));
  EXPECT_EQ(rb.size(), 10u);
  EXPECT_EQ(rb.inserted(), 25u);
  sim::Rng rng(1);
  Batch b;
  rb.sample(200, rng, b);
  std::set<int> seen;
  for (int j = 0; j < 200; ++j) {
    const float m = b.s(0, j);
    EXPECT_GE(m, 15.0f);  // only the last 10 survive
    EXPECT_EQ(b.a(1, j), -m);
    EXPECT_EQ(b.r(j), 10 * m);
    EXPECT_EQ(b.s_next(2, j), m + 1);
    EXPECT_EQ(b.not_terminal(j), static_cast<int>(m) % 2 == 0 ? 0.0f : 1.0f);
    seen.insert(static_cast<int>(m));
  }
  EXPECT_EQ(seen.size(), 10u);  // uniform: every row shows up
}

TEST(ReplayBuffer, ConcurrentInsertsAndSamplesStayConsistent) {
  ReplayBuffer rb(5000, 3, 2);
  insert_marked(rb, 1.0f);
  std::vector<std::thread> writers;
  for (int t = 0; t < 3; ++t)
    writers.emplace_back([&rb, t] {
      for (int i = 0; i < 20000; ++i) insert_marked(rb, static_cast<float>(t * 100000 + i));
    });
  sim::Rng rng(2);
  Batch b;
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    rb.sample(64, rng, b);
    for (int j = 0; j < 64; ++j, ++checked) {
      ASSERT_EQ(b.s(0, j), b.s(2, j));  // never a half-written row
      ASSERT_EQ(b.a(1, j), -b.s(0, j));
      ASSERT_EQ(b.s_next(0, j), b.s(0, j) + 1);
    }
  }
  for (auto& w : writers) w.join();
  EXPECT_EQ(rb.inserted(), 60001u);
  EXPECT_GT(checked, 0);
}

TEST(ReplayBuffer, SameSeedSameSample) {
  ReplayBuffer rb(100, 3, 2);
  for (int i = 0; i < 100; ++i) insert_marked(rb, static_cast<float>(i));
  sim::Rng r1(7), r2(7);
  Batch a, b;
  rb.sample(32, r1, a);
  rb.sample(32, r2, b);
  EXPECT_EQ(a.s, b.s);
}

}  // namespace
}  // namespace agv::learn
