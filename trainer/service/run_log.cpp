#include "service/run_log.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "viz/scene_png.hpp"
#include "viz/training_reward.hpp"

namespace agv::service {

namespace fs = std::filesystem;

Result<RunLog> RunLog::open(const std::string& dir, bool resume, bool progress) {
  RunLog log;
  log.dir_ = dir;
  log.progress_ = progress;
  const std::string metrics = dir + "/metrics.csv", episodes = dir + "/episodes.csv";
  const bool fresh_metrics = !resume || !fs::exists(metrics);
  log.metrics_csv_.open(metrics, fresh_metrics ? std::ios::trunc : std::ios::app);
  if (!log.metrics_csv_) return Status{StatusCode::io_error, "cannot write '" + metrics + "'"};
  if (fresh_metrics)
    log.metrics_csv_ << "wall_s,env_steps,episodes,updates,updates_per_s,sigma,reward_100,success_100,critic_loss,actor_q,eval_success\n";
  const bool fresh_episodes = !resume || !fs::exists(episodes);
  if (!fresh_episodes) {  // keep Fig. 3 whole across a resume
    AGV_ASSIGN_OR_RETURN(log.rewards_, viz::read_episode_rewards(episodes));
  }
  log.episodes_csv_.open(episodes, fresh_episodes ? std::ios::trunc : std::ios::app);
  if (!log.episodes_csv_) return Status{StatusCode::io_error, "cannot write '" + episodes + "'"};
  if (fresh_episodes) log.episodes_csv_ << viz::kEpisodesCsvHeader << "\n";
  return log;
}

void RunLog::episode(const learn::EpisodeResult& e, std::uint64_t env_steps) {
  ++episodes_;
  rewards_.push_back(e.reward);
  recent_.push_back(e);
  if (recent_.size() > 100) recent_.pop_front();
  episodes_csv_ << episodes_ << "," << env_steps << "," << e.reward << "," << e.steps << "," << sim::to_string(e.outcome) << "\n";
  episodes_csv_.flush();
}

void RunLog::metrics(const MetricsRow& r) {
  metrics_csv_ << r.wall_s << "," << r.env_steps << "," << episodes_ << "," << r.updates << "," << r.updates_per_s << "," << r.sigma
               << "," << recent_reward() << "," << recent_success() << "," << r.critic_loss << "," << r.actor_q << ","
               << r.eval_success << "\n";
  metrics_csv_.flush();
}

void RunLog::progress(const ProgressLine& p) const {
  if (!progress_) return;
  char eta[32] = "";
  if (p.seconds_left >= 0) {
    const int left = static_cast<int>(p.seconds_left);
    std::snprintf(eta, sizeof eta, "  ETA %d:%02d", left / 60, left % 60);
  }
  const bool tty = isatty(2);
  std::fprintf(stderr, "%s[train] %7ld updates  %8lu steps  %6ld episodes  reward %7.1f  success %3.0f%%  eval %3.0f%%  %5.0f upd/s%s   %s",
               tty ? "\r" : "", p.updates, static_cast<unsigned long>(p.env_steps), episodes_, recent_reward(),
               100.0 * recent_success(), 100.0 * p.eval_success, p.updates_per_s, eta, tty ? "" : "\n");
}

void RunLog::end_progress() const {
  if (progress_) std::fprintf(stderr, "\n");
}

Status RunLog::draw_reward_figure() const {
  if (rewards_.empty()) return Status::Ok();
  return viz::write_png(dir_ + "/reward.png", viz::draw_training_reward(rewards_));
}

double RunLog::recent_success() const {
  if (recent_.empty()) return 0.0;
  double n = 0;
  for (const auto& e : recent_) n += e.outcome == sim::Outcome::success;
  return n / static_cast<double>(recent_.size());
}

double RunLog::recent_reward() const {
  double s = 0;
  for (const auto& e : recent_) s += e.reward;
  return recent_.empty() ? 0.0 : s / static_cast<double>(recent_.size());
}

}  // namespace agv::service
