// agv train: the training service (see learn/trainer.hpp).
#include <csignal>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "learn/trainer.hpp"

namespace agv::cli {
namespace {

struct TrainArgs {
  std::string config = std::string(AGV_SOURCE_DIR) + "/trainer/configs/default.yaml";
  std::string out;
  int threads = 2;
  long steps = -1;
  double minutes = -1;
  long seed = -1;
  bool resume = false, json = false;
};

extern "C" void request_stop(int) { learn::g_stop_requested.store(true); }

int run_train(const TrainArgs& a) {
  auto cfg = learn::load_train_config(a.config);
  if (!cfg.ok()) {
    std::fprintf(stderr, "agv train: %s\n", cfg.status().message().c_str());
    return 2;
  }
  if (a.seed >= 0) cfg->seed = static_cast<std::uint64_t>(a.seed);
  learn::TrainOptions opts;
  opts.out_dir = a.out;
  opts.threads = a.threads;
  opts.max_updates = a.steps;
  opts.max_minutes = a.minutes;
  opts.resume = a.resume;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  auto summary = learn::train(*cfg, opts, [](const learn::ExportedModel&) {});
  if (!summary.ok()) {
    std::fprintf(stderr, "agv train: %s\n", summary.status().message().c_str());
    return 2;
  }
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
  sub->add_option("--minutes", args->minutes, "Stop after this much wall time")->check(CLI::PositiveNumber)->excludes(steps);
  sub->add_option("--seed", args->seed, "Override the config's seed")->check(CLI::NonNegativeNumber);
  sub->add_flag("--resume", args->resume, "Continue from OUT/checkpoint.bin");
  sub->add_flag("--json", args->json, "Print the summary as JSON");
  return [args] { return run_train(*args); };
}

}  // namespace agv::cli
