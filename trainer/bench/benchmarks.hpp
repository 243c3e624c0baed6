#pragma once
// Google Benchmark suites behind `agv bench TARGET`. Each registers its
// benchmarks; counters carry the figures the README reports.
namespace agv::bench {

void register_sim_benchmarks();
void register_runtime_benchmarks();
void register_learner_benchmarks(int hidden, int batch);

}  // namespace agv::bench
