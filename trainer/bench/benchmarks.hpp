#pragma once
// Google Benchmark suites behind `agv bench TARGET`. Each registers its
// benchmarks; counters carry the figures the README reports.
namespace agv::bench {

void register_sim_benchmarks();

}  // namespace agv::bench
