#include "service/training_service.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "agv/model_contract.hpp"
#include "agv/planner.hpp"

namespace agv::service {
namespace {

using learn::load_train_config;
using learn::TrainConfig;

namespace fs = std::filesystem;

TrainConfig tiny() {
  auto cfg = load_train_config(std::string(AGV_TEST_DIR) + "/learn/tiny.yaml");
  EXPECT_TRUE(cfg.ok()) << cfg.status().to_string();
  return *cfg;
}

std::string fresh_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/agv_train_" + name;
  fs::remove_all(d);
  return d;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TrainSummary run(const TrainConfig& cfg, const std::string& dir, int threads, long updates, bool resume = false) {
  TrainOptions o;
  o.out_dir = dir;
  o.threads = threads;
  o.max_updates = updates;
  o.resume = resume;
  o.progress = false;
  auto s = train(cfg, o);
  EXPECT_TRUE(s.ok()) << s.status().to_string();
  return s.ok() ? *s : TrainSummary{};
}

TEST(Trainer, OneThreadSameSeedIsBitForBitRepeatable) {
  const TrainConfig cfg = tiny();
  const std::string a = fresh_dir("rep_a"), b = fresh_dir("rep_b"), c = fresh_dir("rep_c");
  const TrainSummary sa = run(cfg, a, 1, 120), sb = run(cfg, b, 1, 120);
  EXPECT_EQ(sa.updates, 120);
  EXPECT_EQ(sa.env_steps, sb.env_steps);
  EXPECT_EQ(slurp(a + "/actor.onnx"), slurp(b + "/actor.onnx"));
  EXPECT_EQ(slurp(a + "/episodes.csv"), slurp(b + "/episodes.csv"));
  TrainConfig other = cfg;
  other.seed = 4;
  run(other, c, 1, 120);
  EXPECT_NE(slurp(a + "/actor.onnx"), slurp(c + "/actor.onnx"));
}

TEST(Trainer, ExportsModelsTheRuntimeAcceptsAndReproduces) {
  const TrainConfig cfg = tiny();
  const std::string d = fresh_dir("export");
  const TrainSummary s = run(cfg, d, 1, 100);
  EXPECT_TRUE(fs::exists(d + "/models/actor_v000001.onnx"));
  EXPECT_TRUE(fs::exists(d + "/models/actor_v000002.onnx"));
  EXPECT_EQ(s.last.version, 2);
  auto model = CompiledModel::load_file(d + "/actor.onnx");
  ASSERT_TRUE(model.ok()) << model.status().to_string();
  // The golden set is the trainer's own forward pass: the runtime reproduces it.
  EXPECT_TRUE(run_model_self_test(*model).ok());
  EXPECT_EQ((*model)->metadata().at(metadata_keys::training_step), "100");
  EXPECT_EQ((*model)->metadata().at("agv.algorithm"), "td3");
  EXPECT_TRUE(Planner::create(*model, PlannerConfig{}).ok());
  const std::string cmd = "/usr/bin/python3 -c \"import onnx; onnx.checker.check_model(onnx.load('" + d + "/actor.onnx'))\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  // Progress artefacts.
  EXPECT_NE(slurp(d + "/metrics.csv").find("updates_per_s"), std::string::npos);
  EXPECT_GT(slurp(d + "/episodes.csv").size(), 40u);
  EXPECT_EQ(slurp(d + "/reward.png").substr(1, 3), "PNG");
}

TEST(Trainer, ResumesFromItsCheckpoint) {
  const TrainConfig cfg = tiny();
  const std::string d = fresh_dir("resume");
  const TrainSummary first = run(cfg, d, 1, 100);
  ASSERT_TRUE(fs::exists(d + "/checkpoint.bin"));
  const TrainSummary second = run(cfg, d, 1, 160, true);
  EXPECT_EQ(first.updates, 100);
  EXPECT_EQ(second.updates, 160);
  EXPECT_GT(second.env_steps, first.env_steps);
  EXPECT_GT(second.last.version, first.last.version);  // versions keep increasing across the restart
  // A checkpoint of another configuration, or a corrupt one, is refused.
  TrainConfig other = cfg;
  other.learner.actor_hidden = {8};
  TrainOptions o;
  o.out_dir = d;
  o.threads = 1;
  o.max_updates = 200;
  o.resume = true;
  o.progress = false;
  EXPECT_EQ(train(other, o).status().code(), StatusCode::mismatch);
  const std::string bytes = slurp(d + "/checkpoint.bin");
  std::ofstream(d + "/checkpoint.bin", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_EQ(train(cfg, o).status().code(), StatusCode::parse_error);
}

TEST(Trainer, StopsAtTheFirstExportThatReachesTheTargetSuccess) {
  TrainConfig cfg = tiny();
  const std::string d = fresh_dir("until");
  TrainOptions o;
  o.out_dir = d;
  o.threads = 1;
  o.max_updates = 10 * cfg.export_every;
  o.until_success = 0.0;  // any export reaches it
  o.progress = false;
  auto s = train(cfg, o);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_EQ(s->updates, cfg.export_every);
  EXPECT_EQ(s->best.version, 1);
}

TEST(Trainer, WorkerThreadsKeepTheInsertRatio) {
  const TrainConfig cfg = tiny();
  const std::string d = fresh_dir("threads");
  const TrainSummary s = run(cfg, d, 3, 150);
  EXPECT_EQ(s.updates, 150);
  const long needed = cfg.warmup_steps + 150 * cfg.inserts_per_update;
  EXPECT_GE(s.env_steps, needed);
  // Two workers may run ahead by their slack (4 lockstep steps each) and one step more.
  EXPECT_LE(s.env_steps, needed + 2 * cfg.envs_per_worker * 4 + 2 * cfg.envs_per_worker);
}

TEST(TrainConfig, RefusesBadFiles) {
  const std::string d = fresh_dir("config");
  fs::create_directories(d);
  std::ofstream(d + "/bad_algo.yaml") << "algo: ppo\n";
  EXPECT_FALSE(load_train_config(d + "/bad_algo.yaml").ok());
  std::ofstream(d + "/bad_type.yaml") << "learner:\n  gamma: lots\n";
  auto t = load_train_config(d + "/bad_type.yaml");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("learner.gamma"), std::string::npos) << t.status().message();
  std::ofstream(d + "/bad_range.yaml") << "learner:\n  gamma: 1.5\n";
  EXPECT_FALSE(load_train_config(d + "/bad_range.yaml").ok());
  EXPECT_EQ(load_train_config(d + "/missing.yaml").status().code(), StatusCode::io_error);
  EXPECT_TRUE(load_train_config(std::string(AGV_SOURCE_DIR) + "/trainer/configs/default.yaml").ok());
}

}  // namespace
}  // namespace agv::service

namespace agv::service {
namespace {

// A model that fails the vehicle's own checks is refused at export: never
// written, so never published.
TEST(ModelExport, AModelThatFailsItsOwnChecksIsNotWritten) {
  const std::string dir = ::testing::TempDir() + "/agv_export_refused";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/models");
  ModelExportConfig cfg;
  cfg.out_dir = dir;
  // no validation scenes: export and checks only
  sim::Rng rng(5);
  learn::Mlp actor({cfg.spec.size(), 16, cfg.action.size()}, learn::Activation::relu, learn::Activation::tanh, rng);
  auto good = export_and_evaluate(cfg, actor, 1, 10, 100);
  ASSERT_TRUE(good.ok()) << good.status().to_string();
  EXPECT_TRUE(std::filesystem::exists(dir + "/models/actor_v000001.onnx"));
  actor.layers()[0].W(3, 7) = std::nanf("");
  auto bad = export_and_evaluate(cfg, actor, 2, 20, 200);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("fails its own checks, not written"), std::string::npos) << bad.status().message();
  EXPECT_FALSE(std::filesystem::exists(dir + "/models/actor_v000002.onnx"));
}

}  // namespace
}  // namespace agv::service
