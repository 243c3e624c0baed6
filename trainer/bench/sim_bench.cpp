// Simulator throughput: environment steps per second on one core with the
// default 360-beam scanner and 4 static obstacles (the README's figure).
#include <benchmark/benchmark.h>

#include "bench/benchmarks.hpp"
#include "eval/episode.hpp"
#include "sim/environment.hpp"

namespace agv::bench {
namespace {

// The benchmark world: a 2 m aisle with 4 round obstacles (r = 0.5 m),
// straight (2 wall segments) or with the paper's 90-degree turn (the walls
// of the arc are ~50 segments).
sim::Environment bench_environment(bool turn) {
  sim::Scenario sc;
  sc.name = turn ? "bench-turn" : "bench-straight";
  if (turn) {
    sc.path = {Vec2{0, 0}, Vec2{3.5, 0}, sim::PathArc{2.0, 90.0}, Vec2{5.5, 8}};
    sc.obstacles = {{{2.0, -0.5}, 0.5, {}}, {{3.0, 0.5}, 0.5, {}}, {{4.9, 1.8}, 0.5, {}}, {{5.0, 4.5}, 0.5, {}}};
  } else {
    sc.path = {Vec2{0, 0}, Vec2{14, 0}};
    sc.obstacles = {{{3.0, -0.5}, 0.5, {}}, {{5.5, 0.6}, 0.5, {}}, {{8.0, -0.5}, 0.5, {}}, {{10.5, 0.6}, 0.5, {}}};
  }
  sc.goal_distance = 10.0;
  sc.seed = 1;
  return *sim::Environment::create(sc, {});
}

// A fixed cycle of commands: gentle weaving, so the AGV keeps moving.
double weave(std::int64_t i) { return 0.4 * std::sin(0.05 * static_cast<double>(i)); }

void BM_SimStep(benchmark::State& state, bool turn) {
  const sim::Environment initial = bench_environment(turn);
  sim::Environment env = initial;
  std::vector<float> ranges(initial.config().laser.beams);
  std::int64_t i = 0;
  for (auto _ : state) {
    env.scan(ranges);
    benchmark::DoNotOptimize(ranges.data());
    env.step(weave(i++), 0.5);
    if (env.outcome() != sim::Outcome::running) env = initial;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["obstacles"] = static_cast<double>(initial.obstacles().size());
  state.counters["edges"] = static_cast<double>(initial.path().edges().size());
  state.counters["beams"] = initial.config().laser.beams;
}

// The same step plus the state vector the policy sees (scan -> S).
void BM_SimStepWithState(benchmark::State& state, bool turn) {
  const sim::Environment initial = bench_environment(turn);
  sim::Environment env = initial;
  const StateSpec spec = sim::state_spec_for(initial.config());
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
  benchmark::RegisterBenchmark("sim/step/360/straight", BM_SimStep, false);
  benchmark::RegisterBenchmark("sim/step/360/turn", BM_SimStep, true);
  benchmark::RegisterBenchmark("sim/step+state/360/straight", BM_SimStepWithState, false);
  benchmark::RegisterBenchmark("sim/step+state/360/turn", BM_SimStepWithState, true);
}

}  // namespace agv::bench
