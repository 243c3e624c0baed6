#pragma once
// What the trainer lets into its replay buffer from remote workers. Every
// batch is checked before a row is inserted:
//   authenticated  signed by a trusted worker key (agv keygen; `agv worker
//                  --key`), unless the run relies on DDS Security instead
//   well-formed    shapes, every float finite, states within the state
//                  builder's clamp, actions in [-1, 1], rewards within the
//                  reward function's bounds, not_terminal 0 or 1
//   rate-limited   inserted only while the learner's samples-per-insert
//                  ratio has room (else dropped: "throttled"), and no worker
//                  above `max_rows_per_second`
// A worker that sends one bad batch (poisoning) or floods is dropped for the
// rest of the run; every worker's figures are kept and reported.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "agv/dds/policy_signature.hpp"
#include "learn/transition.hpp"
#include "sim/reward.hpp"

namespace agv::net {

struct ExperienceLimits {
  learn::TransitionLayout layout;
  float max_abs_state = 2.0f;                // StateBuilder clamps every feature to [-2, 2]
  sim::RewardBounds reward;
  double max_rows_per_second = 50000.0;      // per worker, over a 2 s window: far above one simulator core
  std::vector<std::shared_ptr<dds::Ed25519Key>> trusted;  // worker keys
  bool require_signature = true;             // false: unsigned batches are taken (DDS Security authenticates)
};

struct BatchView {
  std::string worker_id;
  std::uint64_t sequence = 0, model_version = 0;
  std::uint32_t state_size = 0, action_size = 0, count = 0;
  std::span<const float> data;
  std::string key_id;
  dds::Signature signature{};
};

// The bytes a worker signs: the header fields and SHA-256 of the data.
std::string experience_signed_bytes(const BatchView& b);

struct WorkerRecord {
  std::uint64_t batches = 0, rows = 0;          // inserted
  std::uint64_t throttled = 0, refused = 0;     // batches dropped for the rate limit / refused
  bool dropped = false;
  std::string why;                              // of the first refusal or the drop
};

enum class Admission { insert, throttle, refuse };

class ExperienceGuard {
 public:
  explicit ExperienceGuard(ExperienceLimits limits) : limits_(std::move(limits)) {}

  // Whether `b` may be inserted. `take_room(count)` asks the learner's rate
  // limiter for room and takes it (asked only for a batch that passed every
  // check). Drops a worker on a refusal or a flood.
  Admission admit(const BatchView& b, const std::function<bool(std::uint32_t)>& take_room, std::chrono::steady_clock::time_point now);
  const std::map<std::string, WorkerRecord>& workers() const { return workers_; }

 private:
  std::string problem(const BatchView& b) const;  // empty: fine

  ExperienceLimits limits_;
  std::map<std::string, WorkerRecord> workers_;
  struct Window {
    std::chrono::steady_clock::time_point start{};
    std::uint64_t rows = 0;
  };
  std::map<std::string, Window> windows_;
};

}  // namespace agv::net
