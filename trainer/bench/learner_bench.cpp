// Learner throughput: DDPG updates per second (critic, actor through the
// critic, both target networks) on one thread, batch sampled from a full
// replay buffer, for the default state and action sizes; with the products
// in fp32 and, where the CPU has AVX512_BF16, in bfloat16 (`-bf16`, and
// `-bf16-backward` for backward's products alone).
#include <benchmark/benchmark.h>

#include "agv/action.hpp"
#include "agv/state_spec.hpp"
#include "bench/benchmarks.hpp"
#include "learn/ddpg.hpp"
#include "learn/gemm_avx512.hpp"

namespace agv::bench {
namespace {

void BM_LearnerUpdate(benchmark::State& state, int hidden, int batch, bool td3, learn::Products products) {
  const int S = StateSpec{}.size(), A = ActionDecodeConfig{}.size();
  learn::LearnerConfig cfg;
  cfg.td3 = td3;
  cfg.actor_hidden = cfg.critic_hidden = {hidden, hidden};
  cfg.batch_size = batch;
  cfg.products = products;
  sim::Rng rng(1);
  learn::DdpgLearner learner(S, A, cfg, rng);
  learn::ReplayBuffer replay(100000, S, A);
  std::vector<float> s(S), a(A), s2(S);
  for (int i = 0; i < 100000; ++i) {
    for (float& v : s) v = static_cast<float>(rng.uniform());
    for (float& v : a) v = static_cast<float>(rng.uniform(-1, 1));
    for (float& v : s2) v = static_cast<float>(rng.uniform());
    replay.insert({s, a, static_cast<float>(rng.uniform()), s2, rng.bernoulli(0.02)});
  }
  learn::Batch b;
  for (auto _ : state) {
    replay.sample(batch, rng, b);
    const learn::UpdateStats st = learner.update(b, rng);
    benchmark::DoNotOptimize(st.critic_loss);
  }
  state.counters["updates_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["hidden"] = hidden;
  state.counters["batch"] = batch;
}

}  // namespace

void register_learner_benchmarks(int hidden, int batch) {
  std::string shape = std::to_string(hidden);
  shape += 'x';
  shape += std::to_string(batch);
  for (const bool td3 : {false, true})
    for (const learn::Products products : {learn::Products::fp32, learn::Products::bf16, learn::Products::bf16_backward}) {
      const bool fp32 = products == learn::Products::fp32;
      if (!fp32 && !learn::gemm_avx512_bf16_available()) continue;  // it would time the fp32 kernels again
      std::string name = td3 ? "learner/td3" : "learner/ddpg";
      name += fp32 ? "/" : products == learn::Products::bf16 ? "-bf16/" : "-bf16-backward/";
      name += shape;
      benchmark::RegisterBenchmark(name.c_str(), BM_LearnerUpdate, hidden, batch, td3, products)->UseRealTime();
    }
}

}  // namespace agv::bench
