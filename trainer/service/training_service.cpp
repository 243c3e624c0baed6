#include "service/training_service.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "eval/suites.hpp"
#include "files/atomic_file.hpp"
#include "learn/checkpoint.hpp"
#include "learn/collector.hpp"
#include "net/experience_link.hpp"
#include "service/rate_limiter.hpp"
#include "service/run_log.hpp"

namespace agv::service {

std::atomic<bool> g_stop_requested{false};

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using learn::Collector;
using learn::EpisodeResult;
using learn::Mlp;

std::uint64_t worker_seed(std::uint64_t seed, int worker) { return seed * 0x9e3779b97f4a7c15ULL + 7919ULL * (worker + 1); }

RateLimiterConfig limiter_config(const learn::TrainConfig& cfg, std::size_t workers) {
  RateLimiterConfig r;
  r.warmup = static_cast<std::uint64_t>(std::max<long>(cfg.warmup_steps, cfg.learner.batch_size));
  r.inserts_per_update = static_cast<std::uint64_t>(cfg.inserts_per_update);
  // Workers may run ahead of the learner by four lockstep steps each.
  r.slack = static_cast<std::uint64_t>(cfg.envs_per_worker) * workers * 4;
  return r;
}

// The actor the workers act with (the variable source), and the episodes
// they finished that the run log has not seen yet.
struct WorkerShare {
  std::mutex mu;
  std::shared_ptr<const Mlp> actor;
  std::vector<EpisodeResult> episodes;
};

class Run {
 public:
  Run(const learn::TrainConfig& cfg, const TrainOptions& opts, const std::function<void(const ExportedModel&)>& on_export)
      : cfg_(cfg), opts_(opts), on_export_(on_export), env_cfg_(cfg.env()), spec_(sim::state_spec_for(env_cfg_)), learner_rng_(cfg.seed),
        init_rng_(cfg.seed ^ 0xa5a5a5a5ULL), learner_(spec_.size(), action_.size(), cfg.learner, init_rng_),
        replay_(cfg.buffer_size, spec_.size(), action_.size()), limiter_(limiter_config(cfg, workers())) {
    export_cfg_.out_dir = opts.out_dir;
    export_cfg_.spec = spec_;
    export_cfg_.action = action_;
    export_cfg_.validation = eval::validation_mix(cfg.eval_episodes, cfg.validation_suites);
    export_cfg_.validate_with_shield = cfg.shield;
    export_cfg_.metadata = {{"agv.algorithm", cfg.learner.td3 ? "td3" : "ddpg"}, {"agv.seed", std::to_string(cfg.seed)}};
  }

  Result<TrainSummary> run() {
    std::error_code ec;
    fs::create_directories(opts_.out_dir + "/models", ec);
    if (ec) return Status{StatusCode::io_error, "cannot create '" + opts_.out_dir + "': " + ec.message()};
    if (workers() == 0 && opts_.remote_domain < 0) return Status{StatusCode::invalid_argument, "no local and no remote workers"};
    for (std::size_t w = 0; w < workers(); ++w)
      collectors_.emplace_back(cfg_.envs_per_worker, cfg_.scene_kinds(), env_cfg_, action_, worker_seed(cfg_.seed, static_cast<int>(w)), cfg_.shielded_share());
    if (opts_.remote_domain >= 0) {
      net::ExperienceLimits limits;
      limits.layout = {spec_.size(), action_.size()};
      limits.reward = sim::reward_bounds(cfg_.reward);
      limits.trusted = opts_.worker_keys;
      limits.require_signature = !opts_.workers_over_dds_security;
      auto sub = net::ExperienceSubscriber::start(
          opts_.remote_domain, std::move(limits), [this](std::uint32_t count) { return limiter_.try_insert(count); },
          [this](std::span<const float> rows, std::uint32_t) { replay_.insert_rows(rows); });
      if (!sub.ok()) return sub.status();
      remote_ = std::move(sub).value();
    }
    if (opts_.resume && fs::exists(checkpoint_path())) {
      if (Status s = restore(); !s.ok()) return s;
    }
    auto log = RunLog::open(opts_.out_dir, opts_.resume, opts_.progress);
    if (!log.ok()) return log.status();
    log_.emplace(std::move(log).value());
    log_->set_episodes(restored_episodes_);
    share_.actor = std::make_shared<Mlp>(learner_.actor());
    start_ = Clock::now();
    if (opts_.threads <= 1 && !collectors_.empty() && !remote_) single_threaded();
    else multi_threaded();
    std::map<std::string, net::WorkerRecord> remote_workers;
    if (remote_) remote_workers = remote_->workers();
    remote_.reset();
    drain_episodes();
    // Final export and checkpoint, also after SIGINT/SIGTERM; never of a
    // diverged learner.
    if (diverged_.empty()) {
      export_model();
      if (Status s = checkpoint(); !s.ok()) return s;
    }
    log_->end_progress();
    TrainSummary sum;
    sum.updates = learner_.updates();
    sum.env_steps = static_cast<long>(limiter_.inserts());
    sum.episodes = log_->episodes();
    sum.seconds = seconds();
    sum.last = last_export_;
    sum.best = best_export_;
    sum.diverged = diverged_;
    sum.remote_workers = std::move(remote_workers);
    return sum;
  }

 private:
  std::size_t workers() const {
    return static_cast<std::size_t>(opts_.local_workers >= 0 ? opts_.local_workers : std::max(1, opts_.threads - 1));
  }
  std::string checkpoint_path() const { return opts_.out_dir + "/checkpoint.bin"; }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  bool should_stop() const {
    if (g_stop_requested.load() || !diverged_.empty()) return true;
    if (opts_.max_updates >= 0 && learner_.updates() >= opts_.max_updates) return true;
    if (opts_.max_minutes >= 0 && seconds() >= 60.0 * opts_.max_minutes) return true;
    if (opts_.until_success >= 0 && exports_ > 0 && best_export_.eval_success >= opts_.until_success) return true;
    return false;
  }

  void collect(Collector& c, const Mlp* actor, std::uint64_t env_steps) {
    std::vector<EpisodeResult> finished;
    const double sigma = cfg_.noise.sigma(static_cast<long>(env_steps));
    const bool warming_up = rewarm_updates_ == 0 && env_steps < static_cast<std::uint64_t>(cfg_.warmup_steps);
    const Collector::Actor act = [actor](const learn::Matrix& s, learn::Matrix& a) { actor->predict(s, a); };
    c.step(warming_up ? nullptr : &act, sigma, replay_, finished);
    {
      std::lock_guard<std::mutex> lock(share_.mu);
      share_.episodes.insert(share_.episodes.end(), finished.begin(), finished.end());
    }
    limiter_.inserted(static_cast<std::uint64_t>(c.envs()));
  }

  void learn_step() {
    replay_.sample(cfg_.learner.batch_size, learner_rng_, batch_);
    stats_ = learner_.update(batch_, learner_rng_);
    const long u = learner_.updates();
    if (!std::isfinite(stats_.critic_loss) || !std::isfinite(stats_.actor_q)) {
      diverged_ = "a non-finite critic loss or Q value at update " + std::to_string(u);
      return;
    }
    if (u % cfg_.sync_every == 0) {
      auto actor = std::make_shared<Mlp>(learner_.actor());
      std::lock_guard<std::mutex> lock(share_.mu);
      share_.actor = std::move(actor);
    }
    limiter_.updated(u);
    if (u % cfg_.export_every == 0) {
      drain_episodes();
      export_model();
    }
    if (u % cfg_.checkpoint_every == 0) report(checkpoint());
  }

  // --threads 1: collection and learning interleaved, in a fixed order.
  void single_threaded() {
    Collector& c = collectors_.front();
    while (!should_stop()) {
      if (limiter_.can_update()) learn_step();
      else collect(c, &learner_.actor(), limiter_.inserts());
      periodic();
    }
  }

  void multi_threaded() {
    std::vector<std::thread> threads;
    for (Collector& c : collectors_) {
      threads.emplace_back([this, &c] {
        std::uint64_t steps = 0;
        while (limiter_.await_room(steps)) {
          std::shared_ptr<const Mlp> actor;
          {
            std::lock_guard<std::mutex> lock(share_.mu);
            actor = share_.actor;
          }
          collect(c, actor.get(), steps);
        }
      });
    }
    while (!should_stop()) {
      if (!limiter_.await_update(std::chrono::milliseconds(100))) continue;
      learn_step();
      periodic();
    }
    limiter_.stop();
    for (auto& t : threads) t.join();
  }

  void periodic() {
    const auto now = Clock::now();
    if (now - last_progress_ < std::chrono::seconds(1)) return;
    last_progress_ = now;
    drain_episodes();
    write_metrics();
    ProgressLine p{learner_.updates(), limiter_.inserts(), last_ups_, last_export_.eval_success, -1.0};
    if (opts_.max_updates > 0 && last_ups_ > 0) p.seconds_left = static_cast<double>(opts_.max_updates - learner_.updates()) / last_ups_;
    else if (opts_.max_minutes > 0) p.seconds_left = std::max(0.0, 60.0 * opts_.max_minutes - seconds());
    log_->progress(p);
  }

  void drain_episodes() {
    std::vector<EpisodeResult> eps;
    {
      std::lock_guard<std::mutex> lock(share_.mu);
      eps.swap(share_.episodes);
    }
    const std::uint64_t steps = limiter_.inserts();
    for (const EpisodeResult& e : eps) log_->episode(e, steps);
  }

  void write_metrics() {
    const double t = seconds();
    last_ups_ = t > 0 ? static_cast<double>(learner_.updates() - updates_at_start_) / t : 0.0;
    const std::uint64_t steps = limiter_.inserts();
    log_->metrics({t, steps, learner_.updates(), last_ups_, cfg_.noise.sigma(static_cast<long>(steps)), stats_.critic_loss,
                   stats_.actor_q, last_export_.eval_success});
  }

  // A failure of a periodic step is reported and the run goes on: the last
  // good files stay in place.
  void report(const Status& s) const {
    if (!s.ok()) std::fprintf(stderr, "\n[train] %s\n", s.message().c_str());
  }

  void export_model() {
    if (learner_.updates() == 0 || learner_.updates() == last_export_.updates) return;
    if (!learner_.actor().finite()) {
      diverged_ = "a non-finite actor weight at update " + std::to_string(learner_.updates());
      return;
    }
    // Golden-set candidates: states the policy meets, from the replay buffer
    // (a stream of its own per export, so exports never change the learner's
    // draws and a resumed run picks the same ones).
    learn::Batch probe;
    sim::Rng probe_rng(cfg_.seed ^ (0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(exports_ + 1)));
    if (replay_.size() > 0) replay_.sample(512, probe_rng, probe);
    auto e = export_and_evaluate(export_cfg_, learner_.actor(), opts_.version_base + ++exports_, learner_.updates(),
                                 limiter_.inserts(), probe.s);
    if (!e.ok()) {
      report(e.status());
      return;
    }
    last_export_ = std::move(e).value();
    if (last_export_.eval_success >= best_export_.eval_success) {
      best_export_ = last_export_;
      report(files::write_file_atomic(opts_.out_dir + "/best.onnx", best_export_.onnx));
    }
    write_metrics();
    if (on_export_) on_export_(last_export_);
  }

  Status checkpoint() {
    const learn::DdpgLearner::State nets = learner_.state();
    for (const Mlp* net : {nets.actor, nets.actor_target, nets.critic1, nets.critic1_target, nets.critic2, nets.critic2_target})
      if (!net->finite()) {
        diverged_ = "a non-finite network weight at update " + std::to_string(learner_.updates());
        return Status::Ok();  // the last good checkpoint stays
      }
    learn::CheckpointData d;
    d.config = cfg_.describe();
    d.counters = {learner_.updates(), limiter_.inserts(), log_->episodes(), exports_, best_export_.eval_success};
    auto push_rng = [&](const sim::Rng& r) { d.rng_states.insert(d.rng_states.end(), r.state(), r.state() + 4); };
    push_rng(learner_rng_);
    for (Collector& c : collectors_) push_rng(c.rng());
    if (cfg_.checkpoint_replay) {
      d.has_replay = true;
      d.replay = replay_.storage();
      d.replay_inserted = replay_.inserted();
    }
    Status s = learn::write_checkpoint(checkpoint_path(), learner_, d);
    report(log_->draw_reward_figure());
    return s;
  }

  Status restore() {
    learn::CheckpointData d;
    d.config = cfg_.describe();
    d.replay.resize(replay_.storage().size());
    if (Status s = learn::read_checkpoint(checkpoint_path(), learner_, d); !s.ok()) return s;
    if (d.rng_states.size() != 4 * (1 + collectors_.size()))
      return {StatusCode::mismatch, "checkpoint was written with another --threads"};
    learner_rng_.set_state(d.rng_states.data());
    for (std::size_t i = 0; i < collectors_.size(); ++i) collectors_[i].rng().set_state(d.rng_states.data() + 4 * (i + 1));
    limiter_.restore(d.counters.env_steps, d.counters.updates, !d.has_replay);
    restored_episodes_ = d.counters.episodes;
    exports_ = d.counters.exports;
    best_export_.eval_success = d.counters.best_success;
    updates_at_start_ = learner_.updates();
    last_export_.updates = learner_.updates();
    if (d.has_replay) replay_.restore(std::move(d.replay), d.replay_inserted);
    else rewarm_updates_ = learner_.updates();  // the learner waits for a fresh warm-up's worth of data
    std::fprintf(stderr, "[train] resumed at %ld updates from %s%s\n", learner_.updates(), checkpoint_path().c_str(),
                 d.has_replay ? "" : " (replay buffer refilled)");
    return Status::Ok();
  }

  learn::TrainConfig cfg_;
  TrainOptions opts_;
  std::function<void(const ExportedModel&)> on_export_;
  sim::EnvConfig env_cfg_;
  ActionDecodeConfig action_;
  StateSpec spec_;
  sim::Rng learner_rng_, init_rng_;
  learn::DdpgLearner learner_;
  learn::ReplayBuffer replay_;
  RateLimiter limiter_;
  ModelExportConfig export_cfg_;
  std::deque<Collector> collectors_;
  std::unique_ptr<net::ExperienceSubscriber> remote_;
  WorkerShare share_;
  std::optional<RunLog> log_;
  learn::Batch batch_;
  learn::UpdateStats stats_;
  Clock::time_point start_, last_progress_;
  double last_ups_ = 0.0;
  long updates_at_start_ = 0, exports_ = 0, restored_episodes_ = 0, rewarm_updates_ = 0;
  std::string diverged_;  // why learning stopped, when it diverged
  ExportedModel last_export_, best_export_{"", 0, 0, -1.0, {}, {}};
};

// The replay buffer is allocated whole at the start: refuse one that does not
// fit in this machine's memory (with room for everything else) before trying.
Status check_replay_memory(const learn::TrainConfig& cfg) {
  const learn::TransitionLayout row{sim::state_spec_for(cfg.env()).size(), ActionDecodeConfig{}.size()};
  const double need = static_cast<double>(cfg.buffer_size) * static_cast<double>(row.stride() * sizeof(float));
  const double have = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (have > 0 && need > 0.75 * have) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "learner.buffer_size %zu needs %.1f GB of replay memory; this machine has %.1f GB (75 %% may be used)",
                  cfg.buffer_size, need / 1e9, have / 1e9);
    return {StatusCode::out_of_range, msg};
  }
  return Status::Ok();
}

}  // namespace

Result<TrainSummary> train(const learn::TrainConfig& cfg, const TrainOptions& opts, const std::function<void(const ExportedModel&)>& on_export) {
  if (opts.out_dir.empty()) return Status{StatusCode::invalid_argument, "train: no output directory"};
  AGV_RETURN_IF_ERROR(check_replay_memory(cfg));
  Run run(cfg, opts, on_export);
  return run.run();
}

}  // namespace agv::service
