#pragma once
// What a training run tells the people watching it: metrics.csv (one row a
// second and one per export), episodes.csv (one row per finished episode),
// the progress line on stderr, and the paper's Fig. 3 (reward.png). The loop
// hands values in; nothing here knows how they were computed.
#include <cstdint>
#include <deque>
#include <fstream>
#include <string>
#include <vector>

#include "agv/status.hpp"
#include "learn/collector.hpp"

namespace agv::service {

struct MetricsRow {
  double wall_s = 0;
  std::uint64_t env_steps = 0;
  long updates = 0;
  double updates_per_s = 0, sigma = 0, critic_loss = 0, actor_q = 0, eval_success = 0;
};

struct ProgressLine {
  long updates = 0;
  std::uint64_t env_steps = 0;
  double updates_per_s = 0, eval_success = 0;
  double seconds_left = -1;  // < 0: unknown
};

class RunLog {
 public:
  // Opens the logs in `dir`; `resume` appends to existing ones (and reads the
  // rewards so far back, so Fig. 3 stays whole), else starts them afresh.
  static Result<RunLog> open(const std::string& dir, bool resume, bool progress);

  void episode(const learn::EpisodeResult& e, std::uint64_t env_steps);
  void metrics(const MetricsRow& row);
  void progress(const ProgressLine& p) const;
  void end_progress() const;  // ends the progress line
  Status draw_reward_figure() const;

  long episodes() const { return episodes_; }
  void set_episodes(long n) { episodes_ = n; }  // counters restored from a checkpoint
  double recent_success() const;                // over the last 100 episodes
  double recent_reward() const;

 private:
  std::string dir_;
  bool progress_ = true;
  std::ofstream metrics_csv_, episodes_csv_;
  long episodes_ = 0;
  std::deque<learn::EpisodeResult> recent_;
  std::vector<double> rewards_;
};

}  // namespace agv::service
