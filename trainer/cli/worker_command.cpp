// agv worker: a remote experience worker. It drives simulated AGVs with the
// newest actor it received (signed, verified) plus exploration noise, and
// publishes the transitions on agv/experience for `agv train --remote-workers`.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <random>

#include "agv/dds/policy_subscriber.hpp"
#include "cli/arg_checks.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"
#include "files/data_dir.hpp"
#include "eval/episode.hpp"
#include "export/actor_export.hpp"
#include "learn/collector.hpp"
#include "learn/train_config.hpp"
#include "net/experience_link.hpp"

namespace agv::cli {
namespace {

struct WorkerArgs {
  std::string config = files::data_path("configs/default.yaml");
  std::vector<std::string> trust;
  std::string id, key;
  int domain = 0, batch = 256;
  double seconds = 60.0;
  std::uint64_t seed = 100;
};

std::atomic<bool> g_worker_stop{false};
extern "C" void worker_stop(int) { g_worker_stop.store(true); }

int fail(const Status& s) { return cli::fail("worker", s); }

// The slot needs a model before the first update arrives: a version-0
// placeholder, never used to act (the worker explores uniformly until then).
std::unique_ptr<dds::SlotEntry> placeholder(const PlannerConfig& pc) {
  exporter::ActorExport a;
  a.spec = pc.spec;
  a.action = pc.action;
  a.model_version = 0;
  exporter::DenseLayer L;
  L.weight = Eigen::MatrixXf::Zero(pc.action.size(), pc.spec.size());
  L.bias = Eigen::VectorXf::Zero(pc.action.size());
  L.activation = exporter::Activation::tanh;
  a.layers = {L};
  const std::string bytes = *exporter::export_actor(a);
  auto model = CompiledModel::load_bytes({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
  return std::make_unique<dds::SlotEntry>(dds::SlotEntry{0, *model, Planner::create(*model, pc).value(), 0});
}

int run_worker(const WorkerArgs& a) {
  auto cfg = learn::load_train_config(a.config);
  if (!cfg.ok()) return fail(cfg.status());
  const std::string id = a.id.empty() ? "worker-" + std::to_string(getpid()) : a.id;
  const sim::EnvConfig env = cfg->env();
  PlannerConfig pc;
  pc.spec = sim::state_spec_for(env);
  dds::ModelSlot slot(placeholder(pc));
  // A worker explores with the newest policy at once: no shadow, no probation.
  dds::ModelRollout rollout(slot, slot.acquire()->model, 0, pc, {.shadow = {.decisions = 0}, .probation = {.decisions = 0}});
  dds::SubscriberConfig sc;
  sc.domain = a.domain;
  sc.vehicle_id = id;
  sc.verifier.planner = pc;
  auto trusted = dds::load_public_keys(a.trust);
  if (!trusted.ok()) return fail(trusted.status());
  sc.verifier.trusted.assign(trusted->begin(), trusted->end());
  auto sub = dds::PolicySubscriber::start(sc, rollout, [&](const dds::PolicyEvent& e) {
    const bool rejected = e.kind == dds::ModelEventKind::rejected;
    std::fprintf(stderr, "[%s] %s version %llu%s%s\n", id.c_str(), dds::to_string(e.kind), static_cast<unsigned long long>(e.version),
                 rejected ? ": " : "", rejected ? dds::to_string(e.reason) : "");
  });
  if (!sub.ok()) return fail(sub.status());
  std::shared_ptr<const dds::Ed25519Key> signer;
  if (!a.key.empty()) {
    auto k = dds::Ed25519Key::load_private_pem(a.key);
    if (!k.ok()) return fail(k.status());
    signer = std::make_shared<const dds::Ed25519Key>(std::move(k).value());
  }
  auto out = net::ExperiencePublisher::create(a.domain, id, pc.spec.size(), pc.action.size(), a.batch, signer);
  if (!out.ok()) return fail(out.status());

  learn::Collector collector(cfg->envs_per_worker, cfg->scene_kinds(), env, pc.action, a.seed, cfg->shielded_share());
  std::shared_ptr<const CompiledModel> acting_model;
  std::unique_ptr<Session> session;
  std::vector<float> in(pc.spec.size()), act(pc.action.size());
  const learn::Collector::Actor actor = [&](const learn::Matrix& s, learn::Matrix& out_actions) {
    out_actions.resize(pc.action.size(), s.cols());
    for (Eigen::Index j = 0; j < s.cols(); ++j) {
      std::copy(s.col(j).data(), s.col(j).data() + s.rows(), in.begin());
      (void)session->run(in, act);
      std::copy(act.begin(), act.end(), out_actions.col(j).data());
    }
  };
  std::signal(SIGINT, worker_stop);
  std::signal(SIGTERM, worker_stop);
  const auto start = std::chrono::steady_clock::now();
  std::vector<learn::EpisodeResult> finished;
  long steps = 0;
  while (!g_worker_stop.load() && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < a.seconds) {
    dds::SlotEntry* e = slot.acquire();
    if (e->model_version > 0 && e->model != acting_model) {
      acting_model = e->model;
      session = std::make_unique<Session>(acting_model);
      (*out)->set_model_version(e->model_version);
    }
    collector.step(session ? &actor : nullptr, cfg->noise.sigma(steps), **out, finished);
    steps += collector.envs();
  }
  (void)(*out)->flush();
  std::printf("%s: published %llu transitions in %ld steps, %zu episodes, last model version %llu\n", id.c_str(),
              static_cast<unsigned long long>((*out)->published()), steps, finished.size(),
              static_cast<unsigned long long>(slot.model_version()));
  return 0;
}

}  // namespace

Runner add_worker_command(CLI::App& app) {
  auto args = std::make_shared<WorkerArgs>();
  CLI::App* sub = app.add_subcommand("worker", "Remote experience worker: simulate with the newest actor, publish transitions over DDS");
  sub->add_option("--config", args->config, "Training config (environments, noise)")->check(CLI::ExistingFile);
  sub->add_option("--trust", args->trust, "Trusted public key(s) for policy updates")->required()->check(CLI::ExistingFile);
  sub->add_option("--domain", args->domain, "DDS domain id (CYCLONEDDS_URI is honoured)")->check(CLI::Range(0, 230));
  sub->add_option("--seconds", args->seconds, "Run this long")->check(finite_positive());
  sub->add_option("--seed", args->seed, "Seed of this worker's scenarios and noise")->check(seed_check());
  sub->add_option("--batch", args->batch, "Transitions per published batch")->check(CLI::Range(1, 16384));
  sub->add_option("--id", args->id, "Worker id");
  sub->add_option("--key", args->key, "Private key that signs every batch (agv keygen; the trainer's --worker-key is its .pub)")
      ->check(CLI::ExistingFile);
  return [args] { return run_worker(*args); };
}

}  // namespace agv::cli
