// The runtime's latency: the actor forward pass through the ONNX engine next
// to a hand-written Eigen mat-vec chain of the same shape, and a full
// Planner::decide() from a 360-beam scan.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "agv/planner.hpp"
#include "bench/benchmarks.hpp"
#include "files/data_dir.hpp"
#include "bench/latency.hpp"
#include "eval/episode.hpp"
#include "export/actor_export.hpp"
#include "sim/environment.hpp"
#include "sim/scenario.hpp"

namespace agv::bench {
namespace {

std::vector<exporter::DenseLayer> random_layers(const std::vector<int>& sizes, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> n(0.0f, 0.2f);
  std::vector<exporter::DenseLayer> layers;
  for (std::size_t i = 0; i + 1 < sizes.size(); ++i) {
    exporter::DenseLayer L;
    L.weight = Eigen::MatrixXf::NullaryExpr(sizes[i + 1], sizes[i], [&] { return n(gen); });
    L.bias = Eigen::VectorXf::NullaryExpr(sizes[i + 1], [&] { return n(gen); });
    L.activation = i + 2 == sizes.size() ? exporter::Activation::tanh : exporter::Activation::relu;
    layers.push_back(std::move(L));
  }
  return layers;
}

std::shared_ptr<const CompiledModel> compile(const std::string& bytes, const LoadOptions& opts = {}) {
  auto m = CompiledModel::load_bytes({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, opts);
  if (!m.ok()) throw std::runtime_error(m.status().to_string());
  return *m;
}

// One run of `batch` states (a model exported with a named batch dimension,
// bound at load): p50_us is per run; per_state_us divides it by the batch.
// `kernels`: LoadOptions::kernels ("auto": what a vehicle gets).
void BM_Forward(benchmark::State& state, std::vector<int> sizes, int batch, std::string kernels) {
  exporter::MlpModel m;
  m.layers = random_layers(sizes, 1);
  m.batch_dim = batch > 1 ? "N" : "";
  LoadOptions opts;
  opts.dims = {{"N", batch}};
  opts.kernels = kernels;
  Session session(compile(*exporter::mlp_to_onnx(m), opts));
  std::vector<float> x(static_cast<std::size_t>(batch * sizes.front()), 0.25f), y(static_cast<std::size_t>(batch * sizes.back()));
  measure_latency(state, [&] {
    (void)session.run(x, y);
    benchmark::DoNotOptimize(y.data());
  });
  state.counters["per_state_us"] = state.counters["p50_us"] / batch;
}

// The baseline: what one would write by hand with Eigen for the same MLP.
void BM_EigenBaseline(benchmark::State& state, std::vector<int> sizes) {
  const auto layers = random_layers(sizes, 1);
  Eigen::VectorXf x = Eigen::VectorXf::Constant(sizes.front(), 0.25f);
  Eigen::VectorXf h1(sizes[1]), h2(sizes[2]), y(sizes[3]);
  measure_latency(state, [&] {
    h1.noalias() = layers[0].weight * x;
    h1 = (h1 + layers[0].bias).cwiseMax(0.0f);
    h2.noalias() = layers[1].weight * h1;
    h2 = (h2 + layers[1].bias).cwiseMax(0.0f);
    y.noalias() = layers[2].weight * h2;
    y = (y + layers[2].bias).array().tanh().matrix();
    benchmark::DoNotOptimize(y.data());
  });
}

// The scenes decide() is timed in: the paper's straight aisle, its turn, and
// the straight aisle as the first 10 m of a 2000 m winding route (S-bends of
// radius 5 m), whose surroundings at the AGV are the straight one's.
enum class Route { straight, turn, long_route };

Result<sim::Scenario> decide_scene(Route route) {
  auto sc = sim::load_scenario(files::data_path(route == Route::turn ? "scenarios/paper-turn.yaml" : "scenarios/paper-straight.yaml"));
  if (!sc.ok()) return sc.status();
  if (route == Route::long_route)
    for (int i = 0; i < 255; ++i) sc->path.push_back(sim::PathArc{5.0, i % 2 == 0 ? 90.0 : -90.0});
  return sc;
}

// decide() 1.5 m into the scene (a stamped scan sequence, below), with the
// shipped model when it is there and a random actor of the default shape
// otherwise.
void BM_Decide(benchmark::State& state, Route route) {
  const PlannerConfig cfg;
  std::shared_ptr<const CompiledModel> model;
  const std::string shipped = files::data_path("models/agv_actor.onnx");
  if (std::filesystem::exists(shipped)) {
    auto m = CompiledModel::load_file(shipped);
    if (m.ok()) model = *m;
  }
  if (!model) {
    exporter::ActorExport a;
    a.spec = cfg.spec;
    a.action = cfg.action;
    a.layers = random_layers({cfg.spec.size(), 128, 128, cfg.action.size()}, 2);
    model = compile(*exporter::export_actor(a));
  }
  auto planner = Planner::create(model, cfg);
  if (!planner.ok()) {
    state.SkipWithError(planner.status().to_string().c_str());
    return;
  }
  auto scene = decide_scene(route);
  if (!scene.ok()) {  // the shipped scenarios are not where this binary looks (AGV_DATA_DIR)
    state.SkipWithError(scene.status().to_string().c_str());
    return;
  }
  auto env = sim::Environment::create(*scene, {});
  if (!env.ok()) {
    state.SkipWithError(env.status().to_string().c_str());
    return;
  }
  // As a vehicle calls it: one scan after another at the scan rate, stamped,
  // so that S_motion and the shield's closing speeds are worked out each call
  // (with one stamp for every call they would be skipped). 20 scans of the
  // AGV driving on its own decisions from 1.5 m in (the first obstacle in
  // view), replayed in a loop; the jump back at the loop's end reads as a pose
  // jump, as it should.
  for (int i = 0; i < 31; ++i) env->step(0.0, 0.5);
  planner->prepare(env->path());
  constexpr int kFrames = 20;
  const double dt = env->config().dt;
  std::vector<std::vector<float>> scans(kFrames, std::vector<float>(cfg.spec.laser.beams));
  std::vector<Pose2> poses(kFrames);
  std::vector<double> speeds(kFrames);
  for (int f = 0; f < kFrames; ++f) {
    env->scan(scans[f]);
    poses[f] = env->pose();
    speeds[f] = env->speed();
    const Decision drive = planner->decide(scans[f], poses[f], env->path(), speeds[f], env->goal_s(), f * dt);
    env->step(drive.curvature, drive.speed);
  }
  Decision d;
  double calls = 0, driving = 0;
  measure_latency(state, [&] {
    const int f = static_cast<int>(calls) % kFrames;
    d = planner->decide(scans[f], poses[f], env->path(), speeds[f], env->goal_s(), (kFrames + calls) * dt);
    calls += 1, driving += d.reason == DecisionReason::driving;
    benchmark::DoNotOptimize(d.curvature);
  }, kFrames);
  state.counters["driving_share"] = driving / calls;
  state.counters["shield_intervened"] = d.shield_intervened;
  state.counters["state_us"] = d.timings.state_us;
  state.counters["forward_us"] = d.timings.forward_us;
  state.counters["path_segments"] = static_cast<double>(env->path().points().size() - 1);
}

}  // namespace

void register_runtime_benchmarks() {
  for (const std::vector<int>& s : {std::vector<int>{48, 64, 64, 4}, {48, 128, 128, 4}, {64, 256, 256, 4}}) {
    const std::string shape = std::to_string(s[0]) + "-" + std::to_string(s[1]) + "-" + std::to_string(s[2]) + "-" + std::to_string(s[3]);
    benchmark::RegisterBenchmark(("forward/" + shape).c_str(), BM_Forward, s, 1, "auto");
    benchmark::RegisterBenchmark(("eigen_baseline/" + shape).c_str(), BM_EigenBaseline, s);
  }
  // Each kernel set this CPU has, by name (a vehicle gets "auto", the first that runs).
  for (const char* kernels : {"avx512", "avx2", "portable"})
    if (kernels_available(kernels))
      benchmark::RegisterBenchmark((std::string("forward/48-128-128-4/") + kernels).c_str(), BM_Forward,
                                   std::vector<int>{48, 128, 128, 4}, 1, kernels);
  benchmark::RegisterBenchmark("forward/batch32/48-128-128-4", BM_Forward, std::vector<int>{48, 128, 128, 4}, 32, "auto");
  benchmark::RegisterBenchmark("decide/360", BM_Decide, Route::straight);
  benchmark::RegisterBenchmark("decide/360/turn", BM_Decide, Route::turn);
  benchmark::RegisterBenchmark("decide/360/long-route", BM_Decide, Route::long_route);
}

}  // namespace agv::bench
