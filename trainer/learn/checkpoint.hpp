#pragma once
// Training checkpoints: networks, target networks, optimizer state, RNG
// states, counters and (optionally) the replay buffer, in one binary file
// written atomically (temp file, fsync, rename), so a run killed at any
// moment, even by SIGKILL, resumes from the last complete checkpoint.
#include <cstdint>
#include <string>
#include <vector>

#include "agv/status.hpp"
#include "learn/ddpg.hpp"

namespace agv::learn {

struct CheckpointCounters {
  long updates = 0;
  std::uint64_t env_steps = 0;
  long episodes = 0;
  long exports = 0;
  double best_success = -1.0;
};

struct CheckpointData {
  std::string config;  // TrainConfig::describe(): a checkpoint resumes only the run it came from
  CheckpointCounters counters;
  std::vector<std::uint64_t> rng_states;  // 4 words per generator: learner first, then each worker
  bool has_replay = false;
  std::vector<float> replay;
  std::uint64_t replay_inserted = 0;
};

Status write_checkpoint(const std::string& path, DdpgLearner& learner, const CheckpointData& data);
Status read_checkpoint(const std::string& path, DdpgLearner& learner, CheckpointData& data);

}  // namespace agv::learn
