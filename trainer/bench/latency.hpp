#pragma once
// Per-call latency percentiles for microsecond-scale calls: each call is
// timed on its own (steady_clock, ~20 ns overhead) into a preallocated sample
// buffer, and the benchmark reports p50_us, p99_us and allocs_per_call.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "agv/testing/alloc_counter.hpp"

namespace agv::bench {

template <typename F>
void measure_latency(benchmark::State& state, F&& call) {
  std::vector<double> samples;
  samples.reserve(1 << 22);
  for (int i = 0; i < 100; ++i) call();  // warm caches and lazy setup
  const std::size_t allocs_before = testing::allocations();
  std::size_t calls = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    call();
    const auto t1 = std::chrono::steady_clock::now();
    if (samples.size() < samples.capacity()) samples.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    ++calls;
  }
  const std::size_t allocs = testing::allocations() - allocs_before;
  std::sort(samples.begin(), samples.end());
  auto pct = [&](double p) { return samples.empty() ? 0.0 : samples[static_cast<std::size_t>(p * (samples.size() - 1))]; };
  state.counters["p50_us"] = pct(0.50);
  state.counters["p99_us"] = pct(0.99);
  state.counters["allocs_per_call"] = calls ? static_cast<double>(allocs) / static_cast<double>(calls) : 0.0;
}

}  // namespace agv::bench
