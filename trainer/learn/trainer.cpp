#include "learn/trainer.hpp"

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "agv/onnx_model.hpp"
#include "eval/evaluation.hpp"
#include "export/actor_export.hpp"
#include "learn/checkpoint.hpp"
#include "learn/collector.hpp"
#include "net/experience_link.hpp"
#include "viz/plot_png.hpp"
#include "viz/scene_png.hpp"

namespace agv::learn {

std::atomic<bool> g_stop_requested{false};

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::uint64_t worker_seed(std::uint64_t seed, int worker) { return seed * 0x9e3779b97f4a7c15ULL + 7919ULL * (worker + 1); }

// Everything the threads share, with the rate limiter.
struct Shared {
  std::mutex mu;
  std::condition_variable cv;
  std::uint64_t env_steps = 0;  // inserts
  long updates = 0;
  bool done = false;
  std::shared_ptr<const Mlp> snapshot;  // the actor the workers act with
  std::vector<EpisodeResult> episodes;  // finished, not yet logged
};

class Run {
 public:
  Run(const TrainConfig& cfg, const TrainOptions& opts, const std::function<void(const ExportedModel&)>& on_export)
      : cfg_(cfg), opts_(opts), on_export_(on_export), spec_(eval::state_spec_for(env_cfg_)), learner_rng_(cfg.seed),
        init_rng_(cfg.seed ^ 0xa5a5a5a5ULL),
        learner_(spec_.size(), action_.size(), cfg.learner, init_rng_),
        replay_(cfg.buffer_size, spec_.size(), action_.size()) {}

  Result<TrainSummary> run() {
    std::error_code ec;
    fs::create_directories(opts_.out_dir + "/models", ec);
    if (ec) return Status{StatusCode::io_error, "cannot create '" + opts_.out_dir + "': " + ec.message()};
    const int workers = opts_.local_workers >= 0 ? opts_.local_workers : std::max(1, opts_.threads - 1);
    if (workers == 0 && opts_.remote_domain < 0) return Status{StatusCode::invalid_argument, "no local and no remote workers"};
    for (int w = 0; w < workers; ++w)
      collectors_.emplace_back(cfg_.envs_per_worker, cfg_.scenarios, env_cfg_, action_, worker_seed(cfg_.seed, w));
    if (opts_.remote_domain >= 0) {
      auto sub = net::ExperienceSubscriber::start(opts_.remote_domain, spec_.size(), action_.size(),
                                                  [this](std::span<const float> rows, std::uint32_t count) {
                                                    replay_.insert_rows(rows);
                                                    {
                                                      std::lock_guard<std::mutex> lock(shared_.mu);
                                                      shared_.env_steps += count;
                                                    }
                                                    shared_.cv.notify_all();
                                                  });
      if (!sub.ok()) return sub.status();
      remote_ = std::move(sub).value();
    }
    if (opts_.resume && fs::exists(checkpoint_path())) {
      if (Status s = restore(); !s.ok()) return s;
    }
    open_logs();
    shared_.snapshot = std::make_shared<Mlp>(learner_.actor());
    start_ = Clock::now();
    if (opts_.threads <= 1 && !collectors_.empty() && !remote_) single_threaded();
    else multi_threaded();
    remote_.reset();
    // Final export and checkpoint, also after SIGINT/SIGTERM.
    drain_episodes();
    export_and_evaluate();
    if (Status s = checkpoint(); !s.ok()) return s;
    draw_reward_png();
    if (opts_.progress) std::fprintf(stderr, "\n");
    TrainSummary sum;
    sum.updates = learner_.updates();
    sum.env_steps = static_cast<long>(shared_.env_steps);
    sum.episodes = episodes_logged_;
    sum.seconds = seconds();
    sum.last = last_export_;
    sum.best = best_export_;
    return sum;
  }

 private:
  std::string checkpoint_path() const { return opts_.out_dir + "/checkpoint.bin"; }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count() + resumed_seconds_; }

  bool should_stop() const {
    if (g_stop_requested.load()) return true;
    if (opts_.max_updates >= 0 && learner_.updates() >= opts_.max_updates) return true;
    if (opts_.max_minutes >= 0 && seconds() >= 60.0 * opts_.max_minutes) return true;
    return false;
  }

  // Inserts the learner needs before update number u + 1: a warm-up, then
  // inserts_per_update per update (the rate limiter). A resume without the
  // replay buffer starts the count again from the resume point.
  std::uint64_t inserts_needed(long u) const {
    return base_inserts_ + static_cast<std::uint64_t>(std::max<long>(cfg_.warmup_steps, cfg_.learner.batch_size) +
                                                      (u + 1 - base_updates_) * cfg_.inserts_per_update);
  }

  void collect(Collector& c, const Mlp* actor, std::uint64_t env_steps) {
    std::vector<EpisodeResult> finished;
    const double sigma = cfg_.noise.sigma(static_cast<long>(env_steps));
    const bool warming_up = base_updates_ == 0 && env_steps < static_cast<std::uint64_t>(cfg_.warmup_steps);
    const Collector::Actor act = [actor](const Matrix& s, Matrix& a) { actor->predict(s, a); };
    c.step(warming_up ? nullptr : &act, sigma, replay_, finished);
    std::lock_guard<std::mutex> lock(shared_.mu);
    shared_.env_steps += static_cast<std::uint64_t>(c.envs());
    shared_.episodes.insert(shared_.episodes.end(), finished.begin(), finished.end());
  }

  void learn_step() {
    replay_.sample(cfg_.learner.batch_size, learner_rng_, batch_);
    stats_ = learner_.update(batch_, learner_rng_);
    const long u = learner_.updates();
    if (u % cfg_.sync_every == 0) {
      auto snap = std::make_shared<Mlp>(learner_.actor());
      std::lock_guard<std::mutex> lock(shared_.mu);
      shared_.snapshot = std::move(snap);
      shared_.updates = u;
    } else {
      std::lock_guard<std::mutex> lock(shared_.mu);
      shared_.updates = u;
    }
    shared_.cv.notify_all();
    if (u % cfg_.export_every == 0) {
      drain_episodes();
      export_and_evaluate();
    }
    if (u % cfg_.checkpoint_every == 0) (void)checkpoint();
  }

  // --threads 1: collection and learning interleaved, in a fixed order.
  void single_threaded() {
    Collector& c = collectors_.front();
    while (!should_stop()) {
      if (shared_.env_steps < inserts_needed(learner_.updates())) {
        collect(c, &learner_.actor(), shared_.env_steps);
      } else {
        learn_step();
      }
      periodic();
    }
  }

  void multi_threaded() {
    std::vector<std::thread> threads;
    // Workers may run ahead of the learner by this many inserts, no more.
    const std::uint64_t slack = static_cast<std::uint64_t>(cfg_.envs_per_worker) * collectors_.size() * 4;
    for (Collector& c : collectors_) {
      threads.emplace_back([this, &c, slack] {
        for (;;) {
          std::shared_ptr<const Mlp> actor;
          std::uint64_t steps;
          {
            std::unique_lock<std::mutex> lock(shared_.mu);
            shared_.cv.wait(lock, [&] { return shared_.done || shared_.env_steps < inserts_needed(shared_.updates) + slack; });
            if (shared_.done) return;
            actor = shared_.snapshot;
            steps = shared_.env_steps;
          }
          collect(c, actor.get(), steps);
          shared_.cv.notify_all();
        }
      });
    }
    while (!should_stop()) {
      {
        std::unique_lock<std::mutex> lock(shared_.mu);
        shared_.cv.wait_for(lock, std::chrono::milliseconds(100),
                            [&] { return shared_.env_steps >= inserts_needed(learner_.updates()); });
        if (shared_.env_steps < inserts_needed(learner_.updates())) continue;
      }
      learn_step();
      periodic();
    }
    {
      std::lock_guard<std::mutex> lock(shared_.mu);
      shared_.done = true;
    }
    shared_.cv.notify_all();
    for (auto& t : threads) t.join();
  }

  void periodic() {
    const auto now = Clock::now();
    if (now - last_progress_ < std::chrono::seconds(1)) return;
    last_progress_ = now;
    drain_episodes();
    write_metrics_row();
    if (opts_.progress) print_progress();
  }

  void drain_episodes() {
    std::vector<EpisodeResult> eps;
    std::uint64_t steps;
    {
      std::lock_guard<std::mutex> lock(shared_.mu);
      eps.swap(shared_.episodes);
      steps = shared_.env_steps;
    }
    for (const EpisodeResult& e : eps) {
      ++episodes_logged_;
      episode_rewards_.push_back(e.reward);
      recent_.push_back(e);
      if (recent_.size() > 100) recent_.pop_front();
      episodes_csv_ << episodes_logged_ << "," << steps << "," << e.reward << "," << e.steps << "," << sim::to_string(e.outcome) << "\n";
    }
    episodes_csv_.flush();
  }

  double recent_success() const {
    if (recent_.empty()) return 0.0;
    double n = 0;
    for (const auto& e : recent_) n += e.outcome == sim::Outcome::success;
    return n / static_cast<double>(recent_.size());
  }
  double recent_reward() const {
    double s = 0;
    for (const auto& e : recent_) s += e.reward;
    return recent_.empty() ? 0.0 : s / static_cast<double>(recent_.size());
  }

  void open_logs() {
    const bool fresh_metrics = !fs::exists(opts_.out_dir + "/metrics.csv") || !opts_.resume;
    metrics_csv_.open(opts_.out_dir + "/metrics.csv", fresh_metrics ? std::ios::trunc : std::ios::app);
    if (fresh_metrics)
      metrics_csv_ << "wall_s,env_steps,episodes,updates,updates_per_s,sigma,reward_100,success_100,critic_loss,actor_q,eval_success\n";
    const bool fresh_eps = !fs::exists(opts_.out_dir + "/episodes.csv") || !opts_.resume;
    episodes_csv_.open(opts_.out_dir + "/episodes.csv", fresh_eps ? std::ios::trunc : std::ios::app);
    if (fresh_eps) episodes_csv_ << "episode,env_steps,reward,steps,outcome\n";
    if (!fresh_eps) {  // keep Fig. 3 whole across a resume
      std::ifstream in(opts_.out_dir + "/episodes.csv");
      std::string line;
      std::getline(in, line);
      while (std::getline(in, line)) {
        const auto a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
        if (c != std::string::npos) episode_rewards_.push_back(std::atof(line.substr(b + 1, c - b - 1).c_str()));
      }
    }
  }

  void write_metrics_row() {
    const double t = seconds();
    const double ups = t > 0 ? static_cast<double>(learner_.updates() - updates_at_start_) / (t - resumed_seconds_) : 0.0;
    last_ups_ = ups;
    metrics_csv_ << t << "," << shared_.env_steps << "," << episodes_logged_ << "," << learner_.updates() << "," << ups << ","
                 << cfg_.noise.sigma(static_cast<long>(shared_.env_steps)) << "," << recent_reward() << "," << recent_success() << ","
                 << stats_.critic_loss << "," << stats_.actor_q << "," << last_export_.eval_success << "\n";
    metrics_csv_.flush();
  }

  void print_progress() {
    char eta[32] = "";
    if (opts_.max_updates > 0 && last_ups_ > 0) {
      const double left = static_cast<double>(opts_.max_updates - learner_.updates()) / last_ups_;
      std::snprintf(eta, sizeof eta, "  ETA %d:%02d", static_cast<int>(left) / 60, static_cast<int>(left) % 60);
    } else if (opts_.max_minutes > 0) {
      const double left = std::max(0.0, 60.0 * opts_.max_minutes - seconds());
      std::snprintf(eta, sizeof eta, "  ETA %d:%02d", static_cast<int>(left) / 60, static_cast<int>(left) % 60);
    }
    std::fprintf(stderr, "%s[train] %7ld updates  %8lu steps  %6ld episodes  reward %7.1f  success %3.0f%%  eval %3.0f%%  %5.0f upd/s%s   ",
                 isatty(2) ? "\r" : "", learner_.updates(), static_cast<unsigned long>(shared_.env_steps), episodes_logged_,
                 recent_reward(), 100.0 * recent_success(), 100.0 * last_export_.eval_success, last_ups_, eta);
    if (!isatty(2)) std::fprintf(stderr, "\n");
  }

  void export_and_evaluate() {
    if (learner_.updates() == 0 || learner_.updates() == last_export_.updates) return;
    exporter::ActorExport a;
    a.layers = learner_.actor().to_dense();
    a.spec = spec_;
    a.action = action_;
    a.model_version = opts_.version_base + ++exports_;
    a.training_step = learner_.updates();
    a.extra_metadata = {{"agv.algorithm", cfg_.learner.td3 ? "td3" : "ddpg"}, {"agv.seed", std::to_string(cfg_.seed)},
                        {"agv.env_steps", std::to_string(shared_.env_steps)}};
    auto bytes = exporter::export_actor(a);
    if (!bytes.ok()) return;
    char name[64];
    std::snprintf(name, sizeof name, "/models/actor_v%06ld.onnx", a.model_version);
    const std::string path = opts_.out_dir + name;
    if (!exporter::write_file_atomic(path, *bytes).ok() || !exporter::write_file_atomic(opts_.out_dir + "/actor.onnx", *bytes).ok())
      return;
    ExportedModel e{path, a.model_version, learner_.updates(), 0.0};
    if (cfg_.eval_episodes > 0) {
      auto model = CompiledModel::load_bytes({reinterpret_cast<const std::uint8_t*>(bytes->data()), bytes->size()});
      if (model.ok()) {
        auto summary = eval::evaluate_model(*model, eval::evaluation_scenarios(cfg_.scenarios, cfg_.eval_episodes, 0), false);
        if (summary.ok()) e.eval_success = summary->success_rate;
      }
    }
    last_export_ = e;
    if (e.eval_success >= best_export_.eval_success) {
      best_export_ = e;
      (void)exporter::write_file_atomic(opts_.out_dir + "/best.onnx", *bytes);
    }
    write_metrics_row();
    if (on_export_) on_export_(e);
  }

  void draw_reward_png() {
    if (episode_rewards_.empty()) return;
    std::vector<double> x(episode_rewards_.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i + 1);
    const cv::Mat img = viz::plot_lines({{"episode reward", x, episode_rewards_, {200, 170, 120}, 1},
                                         {"moving average (100)", x, viz::moving_average(episode_rewards_, 100), {150, 40, 20}, 2}},
                                        {"Training reward per episode (the paper's Fig. 3)", "episode", "reward"});
    (void)viz::write_png(opts_.out_dir + "/reward.png", img);
  }

  Status checkpoint() {
    CheckpointData d;
    d.config = cfg_.describe();
    d.counters = {learner_.updates(), shared_.env_steps, episodes_logged_, exports_, best_export_.eval_success};
    auto push_rng = [&](const sim::Rng& r) { d.rng_states.insert(d.rng_states.end(), r.state(), r.state() + 4); };
    push_rng(learner_rng_);
    for (Collector& c : collectors_) push_rng(c.rng());
    if (cfg_.checkpoint_replay) {
      d.has_replay = true;
      d.replay = replay_.storage();
      d.replay_inserted = replay_.inserted();
    }
    Status s = write_checkpoint(checkpoint_path(), learner_, d);
    draw_reward_png();
    return s;
  }

  Status restore() {
    CheckpointData d;
    d.config = cfg_.describe();
    d.replay.resize(replay_.storage().size());
    if (Status s = read_checkpoint(checkpoint_path(), learner_, d); !s.ok()) return s;
    if (d.rng_states.size() != 4 * (1 + collectors_.size()))
      return {StatusCode::mismatch, "checkpoint was written with another --threads"};
    learner_rng_.set_state(d.rng_states.data());
    for (std::size_t i = 0; i < collectors_.size(); ++i) collectors_[i].rng().set_state(d.rng_states.data() + 4 * (i + 1));
    shared_.env_steps = d.counters.env_steps;
    shared_.updates = d.counters.updates;
    episodes_logged_ = d.counters.episodes;
    exports_ = d.counters.exports;
    best_export_.eval_success = d.counters.best_success;
    updates_at_start_ = learner_.updates();
    last_export_.updates = learner_.updates();
    if (d.has_replay) {
      replay_.restore(std::move(d.replay), d.replay_inserted);
    } else {  // the learner waits for a fresh warm-up's worth of data
      base_inserts_ = shared_.env_steps;
      base_updates_ = learner_.updates();
    }
    std::fprintf(stderr, "[train] resumed at %ld updates from %s%s\n", learner_.updates(), checkpoint_path().c_str(),
                 d.has_replay ? "" : " (replay buffer refilled)");
    return Status::Ok();
  }

  TrainConfig cfg_;
  TrainOptions opts_;
  std::function<void(const ExportedModel&)> on_export_;
  sim::EnvConfig env_cfg_;
  ActionDecodeConfig action_;
  StateSpec spec_;
  sim::Rng learner_rng_, init_rng_;
  DdpgLearner learner_;
  ReplayBuffer replay_;
  std::deque<Collector> collectors_;
  std::unique_ptr<net::ExperienceSubscriber> remote_;
  Shared shared_;
  Batch batch_;
  UpdateStats stats_;
  Clock::time_point start_, last_progress_;
  double resumed_seconds_ = 0.0, last_ups_ = 0.0;
  long updates_at_start_ = 0, episodes_logged_ = 0, exports_ = 0;
  std::uint64_t base_inserts_ = 0;
  long base_updates_ = 0;
  std::deque<EpisodeResult> recent_;
  std::vector<double> episode_rewards_;
  std::ofstream metrics_csv_, episodes_csv_;
  ExportedModel last_export_, best_export_{"", 0, 0, -1.0};
};

}  // namespace

Result<TrainSummary> train(const TrainConfig& cfg, const TrainOptions& opts, const std::function<void(const ExportedModel&)>& on_export) {
  if (opts.out_dir.empty()) return Status{StatusCode::invalid_argument, "train: no output directory"};
  Run run(cfg, opts, on_export);
  return run.run();
}

}  // namespace agv::learn
