// agv bench TARGET: Google Benchmark suites. --json prints Google Benchmark's
// JSON (figures as counters); other flags pass through (--benchmark_filter=...).
#include <benchmark/benchmark.h>


#include "bench/benchmarks.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"

namespace agv::cli {
namespace {

struct BenchArgs {
  std::string target;
  bool json = false;
  double min_time = 0.5;
  int hidden = 128, batch = 256;
  std::vector<std::string> extra;
};

int run_bench(const BenchArgs& a) {
  if (a.target == "sim") bench::register_sim_benchmarks();
  else if (a.target == "runtime") bench::register_runtime_benchmarks();
  else if (a.target == "learner") bench::register_learner_benchmarks(a.hidden, a.batch);
  else {
    fail("bench", "unknown target '" + a.target + "' (known: sim, runtime, learner)");
    return 2;
  }
  std::vector<std::string> args = {"agv-bench", "--benchmark_min_time=" + std::to_string(a.min_time)};
  if (a.json) args.push_back("--benchmark_format=json");
  args.insert(args.end(), a.extra.begin(), a.extra.end());
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  int argc = static_cast<int>(argv.size());
  benchmark::Initialize(&argc, argv.data());
  if (benchmark::ReportUnrecognizedArguments(argc, argv.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace

Runner add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand("bench", "Run a benchmark suite (Google Benchmark): sim, runtime, learner");
  sub->add_option("target", args->target, "What to measure: sim | runtime | learner")->required();
  sub->add_flag("--json", args->json, "Print Google Benchmark's JSON");
  sub->add_option("--min-time", args->min_time, "Minimum seconds per benchmark")->check(CLI::Range(0.01, 600.0));
  sub->add_option("--hidden", args->hidden, "learner: hidden layer width")->check(CLI::Range(1, 4096));
  sub->add_option("--batch", args->batch, "learner: batch size")->check(CLI::Range(1, 65536));
  sub->add_option("--benchmark-args", args->extra, "Extra Google Benchmark flags, e.g. --benchmark_filter=step");
  return [args] { return run_bench(*args); };
}

}  // namespace agv::cli
