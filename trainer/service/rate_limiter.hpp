#pragma once
// Samples per insert, as Reverb's SampleToInsertRatio limiter (Acme's replay
// tables use it): the ratio of learner updates to environment steps is fixed,
// so a learning result does not depend on thread timing or on how many
// workers (local threads or remote `agv worker`s) feed the buffer.
//
// Update number u + 1 may run once warmup + (u + 1) * inserts_per_update
// inserts arrived; collectors may run ahead of that by `slack` inserts, no more.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace agv::service {

struct RateLimiterConfig {
  std::uint64_t warmup = 0;              // inserts before the first update
  std::uint64_t inserts_per_update = 1;
  std::uint64_t slack = 0;               // how far collectors may run ahead
};

class RateLimiter {
 public:
  explicit RateLimiter(const RateLimiterConfig& cfg) : cfg_(cfg) {}

  // Counts as they were when a checkpoint was written. `rewarm`: the replay
  // buffer was not restored, so the learner waits for a fresh warm-up.
  void restore(std::uint64_t inserts, long updates, bool rewarm);

  // Collector side: blocks until there is room for more inserts; false once
  // stopped. `inserts` receives the count at that moment.
  bool await_room(std::uint64_t& inserts);
  void inserted(std::uint64_t n);
  // Remote side (another process cannot be made to wait): counts `n` inserts
  // while there is room (the batch may overshoot the slack by itself), else
  // refuses them (the batch is dropped).
  bool try_insert(std::uint64_t n);

  // Learner side: whether the next update may run (no waiting), or waiting
  // for it at most `timeout`.
  bool can_update() const;
  bool await_update(std::chrono::milliseconds timeout);
  void updated(long updates);

  void stop();  // wakes every waiter; await_room returns false from now on
  std::uint64_t inserts() const;
  long updates() const;

 private:
  std::uint64_t needed_locked() const;

  RateLimiterConfig cfg_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::uint64_t inserts_ = 0, base_inserts_ = 0;
  long updates_ = 0, base_updates_ = 0;
  bool stopped_ = false;
};

}  // namespace agv::service
