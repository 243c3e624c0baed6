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

// With `cycle` > 0 the calls replay `cycle` inputs in turn: the benchmark
// also reports worst_input_p50_us, the slowest input's median. On a shared
// machine p99 also measures the host (stretches of a millisecond or more in
// which every call runs slower); this one measures only the work.
template <typename F>
void measure_latency(benchmark::State& state, F&& call, int cycle = 0) {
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
  if (cycle > 0 && samples.size() >= static_cast<std::size_t>(cycle)) {
    double worst = 0.0;
    std::vector<double> input;
    for (std::size_t k = 0; k < static_cast<std::size_t>(cycle); ++k) {
      input.clear();
      for (std::size_t j = k; j < samples.size(); j += static_cast<std::size_t>(cycle)) input.push_back(samples[j]);
      std::nth_element(input.begin(), input.begin() + static_cast<std::ptrdiff_t>(input.size() / 2), input.end());
      worst = std::max(worst, input[input.size() / 2]);
    }
    state.counters["worst_input_p50_us"] = worst;
  }
  std::sort(samples.begin(), samples.end());
  auto pct = [&](double p) { return samples.empty() ? 0.0 : samples[static_cast<std::size_t>(p * (samples.size() - 1))]; };
  state.counters["p50_us"] = pct(0.50);
  state.counters["p99_us"] = pct(0.99);
  state.counters["allocs_per_call"] = calls ? static_cast<double>(allocs) / static_cast<double>(calls) : 0.0;
}

}  // namespace agv::bench
