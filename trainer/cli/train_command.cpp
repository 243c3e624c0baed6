// agv train: the training service (see service/training_service.hpp).
#include <csignal>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/arg_checks.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"
#include "files/data_dir.hpp"
#include "agv/dds/policy_publisher.hpp"
#include "agv/dds/vehicle_status_reader.hpp"
#include "eval/suites.hpp"
#include "service/training_service.hpp"

namespace agv::cli {
namespace {

struct TrainArgs {
  std::string config = files::data_path("configs/default.yaml");
  std::string out;
  int threads = 2;
  long steps = -1;
  double minutes = -1;
  double until_success = -1;
  std::vector<std::string> validation_suites;  // overrides run.validation_suites when given
  std::uint64_t seed = 0;
  CLI::Option* seed_option = nullptr;  // given or not
  bool resume = false, force = false, json = false;
  std::string publish_key, model_id = "agv_actor";
  int domain = 0, local_workers = -1;
  long version_base = 0;
  bool push_improving = false;
  bool remote = false, workers_over_dds_security = false;
  std::vector<std::string> worker_keys;
};

extern "C" void request_stop(int) { service::g_stop_requested.store(true); }

// Never lose a run: a folder that holds one is continued (--resume), set
// aside whole (--force: renamed to OUT.old-N), or refused.
Status prepare_out_dir(const TrainArgs& a) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path out(a.out);
  const bool has_checkpoint = fs::exists(out / "checkpoint.bin", ec);
  if (a.resume) {
    if (!has_checkpoint) return {StatusCode::invalid_argument, "--resume: no checkpoint.bin in '" + a.out + "' to resume from"};
    return Status::Ok();
  }
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) return {StatusCode::invalid_argument, "--out '" + a.out + "' is not a folder"};
  bool holds_run = false;
  for (const char* f : {"checkpoint.bin", "actor.onnx", "best.onnx", "metrics.csv", "episodes.csv", "models"})
    holds_run = holds_run || fs::exists(out / f, ec);
  if (!holds_run) return Status::Ok();
  if (!a.force)
    return {StatusCode::invalid_argument, "'" + a.out + "' holds a training run; --resume continues it, --force sets it aside and starts anew"};
  for (int n = 1; n < 1000; ++n) {
    const fs::path aside = a.out + ".old-" + std::to_string(n);
    if (fs::exists(aside, ec)) continue;
    fs::rename(out, aside, ec);
    if (ec) return {StatusCode::io_error, "cannot set '" + a.out + "' aside: " + ec.message()};
    std::fprintf(stderr, "agv train: the earlier run in '%s' is kept as '%s'\n", a.out.c_str(), aside.c_str());
    return Status::Ok();
  }
  return {StatusCode::io_error, "too many runs set aside next to '" + a.out + "'"};
}

int run_train(const TrainArgs& a) {
  auto cfg = learn::load_train_config(a.config);
  if (!cfg.ok()) {
    return fail("train", cfg.status());
  }
  if (a.seed_option->count() > 0) cfg->seed = a.seed;
  if (!a.validation_suites.empty()) cfg->validation_suites = a.validation_suites;
  if (Status s = prepare_out_dir(a); !s.ok()) return fail("train", s);
  service::TrainOptions opts;
  opts.out_dir = a.out;
  opts.threads = a.threads;
  opts.max_updates = a.steps;
  opts.max_minutes = a.minutes;
  opts.until_success = a.until_success;
  opts.resume = a.resume;
  opts.local_workers = a.local_workers;
  opts.version_base = a.version_base;
  opts.remote_domain = a.remote ? a.domain : -1;
  opts.workers_over_dds_security = a.workers_over_dds_security;
  if (a.remote && a.worker_keys.empty() && !a.workers_over_dds_security)
    return fail("train", {StatusCode::invalid_argument, "--remote-workers needs --worker-key KEY.pub (each worker signs with agv worker --key), "
                                                        "or --workers-over-dds-security when DDS Security authenticates them"});
  auto worker_keys = dds::load_public_keys(a.worker_keys);
  if (!worker_keys.ok()) return fail("train", worker_keys.status());
  opts.worker_keys = *worker_keys;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  // Hot-push: every export is signed and published on agv/policy.
  std::optional<dds::PolicyPublisher> publisher;
  std::optional<dds::Ed25519Key> key;
  std::optional<dds::VehicleStatusReader> vehicles;
  if (!a.publish_key.empty()) {
    auto k = dds::Ed25519Key::load_private_pem(a.publish_key);
    if (!k.ok()) {
      return fail("train", k.status());
    }
    auto p = dds::PolicyPublisher::create(a.domain);
    if (!p.ok()) {
      return fail("train", p.status());
    }
    key.emplace(std::move(k).value());
    publisher.emplace(std::move(p).value());
    auto r = dds::VehicleStatusReader::open(a.domain);
    if (!r.ok()) return fail("train", r.status());
    vehicles.emplace(std::move(r).value());
  }
  double best_pushed = -1.0;
  // What vehicles did with pushed models, said once per event: a refusal
  // from shadow or a rollback means the trainer's export drove worse than
  // the model before it.
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> reported;  // vehicle -> (refused, rolled back) already said
  auto report_vehicles = [&] {
    if (!vehicles) return;
    for (const auto& [id, v] : vehicles->poll()) {
      auto& [refused, rolled] = reported[id];
      if (v.refused > refused && v.last_event == "model_refused")
        std::fprintf(stderr, "\n[train] %s refused version %llu from shadow: %s\n", id.c_str(),
                     static_cast<unsigned long long>(v.last_event_version), v.last_detail.c_str());
      if (v.rolled_back > rolled && v.last_event == "model_rolled_back")
        std::fprintf(stderr, "\n[train] %s rolled version %llu back to %llu: %s\n", id.c_str(),
                     static_cast<unsigned long long>(v.last_event_version), static_cast<unsigned long long>(v.model_version),
                     v.last_detail.c_str());
      refused = v.refused, rolled = v.rolled_back;
    }
  };
  auto on_export = [&](const service::ExportedModel& e) {
    report_vehicles();
    if (!publisher) return;
    // Optionally push only exports that beat every earlier one on validation.
    if (a.push_improving && e.eval_success <= best_pushed) return;
    best_pushed = std::max(best_pushed, e.eval_success);
    auto msg = dds::sign_policy(a.model_id, static_cast<std::uint64_t>(e.version), dds::as_bytes(e.onnx), *key, e.state_spec_hash);
    const Status s = msg.ok() ? publisher->publish_raw(*msg) : msg.status();
    if (!s.ok()) std::fprintf(stderr, "\nagv train: publishing version %ld failed: %s\n", e.version, s.message().c_str());
    (void)publisher->publish_status("trainer", static_cast<std::uint64_t>(e.updates), 0, static_cast<std::uint64_t>(e.version),
                                    e.eval_success);
  };
  auto summary = service::train(*cfg, opts, on_export);
  report_vehicles();
  if (summary.ok() && !summary->diverged.empty())
    return fail("train", "stopped: learning diverged (" + summary->diverged + "); nothing was written after it, the last good checkpoint and models are kept", 1);
  if (!summary.ok()) {
    return fail("train", summary.status());
  }
  for (const auto& [id, w] : summary->remote_workers)
    std::fprintf(stderr, "agv train: remote worker '%s': %llu transitions in %llu batches, %llu batches throttled, %llu refused%s%s\n",
                 id.c_str(), static_cast<unsigned long long>(w.rows), static_cast<unsigned long long>(w.batches),
                 static_cast<unsigned long long>(w.throttled), static_cast<unsigned long long>(w.refused), w.dropped ? "; dropped: " : "",
                 w.why.c_str());
  nlohmann::json j = {{"updates", summary->updates},      {"env_steps", summary->env_steps},
                      {"episodes", summary->episodes},    {"seconds", summary->seconds},
                      {"model", summary->last.path},      {"model_version", summary->last.version},
                      {"eval_success", summary->last.eval_success},
                      {"best_model", summary->best.path}, {"best_eval_success", summary->best.eval_success}};
  if (a.json) std::cout << j.dump() << "\n";
  else
    std::printf("trained %ld updates on %ld environment steps (%ld episodes) in %.0f s; last model %s (eval success %.0f%%), best %s (%.0f%%)\n",
                summary->updates, summary->env_steps, summary->episodes, summary->seconds, summary->last.path.c_str(),
                100 * summary->last.eval_success, summary->best.path.c_str(), 100 * summary->best.eval_success);
  return 0;
}

}  // namespace

Runner add_train_command(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* sub = app.add_subcommand("train", "Train the actor with DDPG/TD3 (worker threads + learner), export ONNX");
  sub->add_option("--config", args->config, "Training config YAML")->check(CLI::ExistingFile);
  sub->add_option("--out", args->out, "Output directory: checkpoints, models/, metrics.csv, reward.png")->required();
  sub->add_option("--threads", args->threads, "Threads: 1 = interleaved and bit-for-bit repeatable; N = N-1 workers + learner")
      ->check(CLI::Range(1, 64));
  auto* steps = sub->add_option("--steps", args->steps, "Stop after this many learner updates")->check(CLI::PositiveNumber);
  sub->add_option("--minutes", args->minutes, "Stop after this much wall time")->check(finite_positive())->excludes(steps);
  sub->add_option("--until-success", args->until_success,
                  "Also stop at the first export whose validation success reaches this fraction (time to quality)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--validation-suites", args->validation_suites, "Override run.validation_suites: the suites validation is split over")
      ->check(CLI::IsMember(eval::validation_suite_names()))
      ->delimiter(',');
  args->seed_option = sub->add_option("--seed", args->seed, "Override the config's seed")->check(seed_check());
  auto* resume = sub->add_flag("--resume", args->resume, "Continue from OUT/checkpoint.bin");
  sub->add_flag("--force", args->force, "OUT holds an earlier run: keep it as OUT.old-N and start anew")->excludes(resume);
  sub->add_flag("--json", args->json, "Print the summary as JSON");
  sub->add_option("--publish-key", args->publish_key, "Sign every exported model with this key and hot-push it over DDS")
      ->check(CLI::ExistingFile);
  sub->add_option("--domain", args->domain, "DDS domain id for --publish-key (CYCLONEDDS_URI is honoured)")->check(CLI::Range(0, 230));
  sub->add_option("--model-id", args->model_id, "Model line published on agv/policy");
  sub->add_option("--local-workers", args->local_workers, "Worker threads here (default threads - 1; 0 with --remote-workers)")
      ->check(CLI::Range(0, 64));
  sub->add_flag("--remote-workers", args->remote, "Also learn from `agv worker`s publishing on --domain");
  sub->add_option("--worker-key", args->worker_keys, "Public key(s) of remote workers: their batches must be signed by one")
      ->check(CLI::ExistingFile);
  sub->add_flag("--workers-over-dds-security", args->workers_over_dds_security,
                "Take unsigned remote batches: DDS Security (CYCLONEDDS_URI) authenticates the workers");
  sub->add_flag("--push-improving", args->push_improving, "Push an export only when its validation success beats every earlier push");
  sub->add_option("--version-base", args->version_base, "Exported versions start above this (vehicles refuse downgrades)")
      ->check(CLI::NonNegativeNumber);
  return [args] { return run_train(*args); };
}

}  // namespace agv::cli
