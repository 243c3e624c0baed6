// Simulator throughput: environment steps per second on one core with the
// default 360-beam scanner and 4 static obstacles (the README's figure).
#include <benchmark/benchmark.h>

#include "bench/benchmarks.hpp"
#include "eval/episode.hpp"
#include "sim/random_scenario.hpp"

namespace agv::bench {
namespace {

sim::Environment bench_environment() {
  sim::RandomScenarioConfig rc;
  rc.obstacles_min = rc.obstacles_max = 4;
  rc.min_gap = 0.65;
  // Draw until a layout holds all four obstacles (the spacing rule may drop some).
  for (std::uint64_t seed = 1;; ++seed) {
    sim::Scenario sc = sim::random_scenario(rc, seed);
    if (sc.obstacles.size() < 4) {
      rc.obstacles_min = rc.obstacles_max = 4;
      rc.goal_distance = 7.0;
      rc.aisle_length = 12.0;
      continue;
    }
    auto env = sim::Environment::create(sc, {});
    if (env.ok()) return *env;
  }
}

// A fixed cycle of commands: gentle weaving, so the AGV keeps moving.
double weave(std::int64_t i) { return 0.4 * std::sin(0.05 * static_cast<double>(i)); }

void BM_SimStep(benchmark::State& state) {
  const sim::Environment initial = bench_environment();
  sim::Environment env = initial;
  std::vector<float> ranges(initial.config().laser.beams);
  std::int64_t i = 0, episodes = 0;
  for (auto _ : state) {
    env.scan(ranges);
    benchmark::DoNotOptimize(ranges.data());
    env.step(weave(i++), 0.5);
    if (env.outcome() != sim::Outcome::running) env = initial, ++episodes;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["obstacles"] = static_cast<double>(initial.obstacles().size());
  state.counters["beams"] = initial.config().laser.beams;
}

// The same step plus the state vector the policy sees (scan -> S).
void BM_SimStepWithState(benchmark::State& state) {
  const sim::Environment initial = bench_environment();
  sim::Environment env = initial;
  const StateSpec spec = eval::state_spec_for(initial.config());
  StateBuilder builder(spec);
  builder.prepare(initial.path());
  std::vector<float> ranges(spec.laser.beams), s(spec.size());
  std::int64_t i = 0;
  for (auto _ : state) {
    env.scan(ranges);
    const Status st = builder.build({ranges, env.pose(), env.speed(), &env.path(), env.goal_s()}, s);
    benchmark::DoNotOptimize(st.ok());
    env.step(weave(i++), 0.5);
    if (env.outcome() != sim::Outcome::running) env = initial;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

void register_sim_benchmarks() {
  benchmark::RegisterBenchmark("sim/step/360", BM_SimStep);
  benchmark::RegisterBenchmark("sim/step+state/360", BM_SimStepWithState);
}

}  // namespace agv::bench
