#pragma once
// The training service: worker threads step simulated AGVs with the latest
// actor plus noise and fill the replay buffer; the learner thread runs
// DDPG/TD3 updates, paced by the rate limiter (samples per insert), so the
// result does not depend on thread timing. Every `export_every` updates the
// actor is exported and evaluated (model_export.hpp) and handed to
// `on_export` (the DDS publisher hooks in there); the run log records it all.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "learn/train_config.hpp"
#include "net/experience_guard.hpp"
#include "service/model_export.hpp"

namespace agv::service {

struct TrainOptions {
  std::string out_dir;
  int threads = 2;           // 1: collection and learning interleaved on one thread (bit-for-bit repeatable)
  long max_updates = -1;     // stop after this many learner updates (-1: no limit)
  double max_minutes = -1;   // stop after this much wall time (-1: no limit)
  double until_success = -1; // stop at the first export whose validation success reaches this (-1: never)
  bool resume = false;
  bool progress = true;      // a progress line on stderr
  int local_workers = -1;    // worker threads here (-1: threads - 1, at least 1; 0: remote workers only)
  int remote_domain = -1;    // >= 0: also learn from `agv worker`s publishing on this DDS domain
  std::vector<std::shared_ptr<dds::Ed25519Key>> worker_keys;  // remote batches must be signed by one of these...
  bool workers_over_dds_security = false;                     // ...unless DDS Security authenticates the workers
  long version_base = 0;     // exported model versions are version_base + 1, + 2, ... (vehicles refuse downgrades)
};

struct TrainSummary {
  long updates = 0, env_steps = 0, episodes = 0;
  double seconds = 0.0;
  ExportedModel last, best;
  // Not empty: the run stopped because learning diverged (a non-finite loss
  // or weight). Nothing was exported or checkpointed after it: the last
  // good checkpoint and models stay as they were.
  std::string diverged;
  std::map<std::string, net::WorkerRecord> remote_workers;  // what each remote worker sent, and whether it was dropped
};

// Set by SIGINT/SIGTERM handlers: the run stops at the next update,
// checkpoints and exports.
extern std::atomic<bool> g_stop_requested;

Result<TrainSummary> train(const learn::TrainConfig& cfg, const TrainOptions& opts,
                           const std::function<void(const ExportedModel&)>& on_export = {});

}  // namespace agv::service
