#include "service/model_export.hpp"

#include <cstdio>

#include "agv/onnx_model.hpp"
#include "agv/planner.hpp"
#include "eval/evaluation.hpp"
#include "export/actor_export.hpp"
#include "files/atomic_file.hpp"

namespace agv::service {

Result<ExportedModel> export_and_evaluate(const ModelExportConfig& cfg, const learn::Mlp& actor, long version, long updates,
                                          std::uint64_t env_steps, const Eigen::MatrixXf& probe_states) {
  exporter::ActorExport a;
  a.layers = actor.to_dense();
  a.spec = cfg.spec;
  a.action = cfg.action;
  a.model_version = version;
  a.training_step = updates;
  a.extra_metadata = cfg.metadata;
  a.extra_metadata["agv.env_steps"] = std::to_string(env_steps);
  a.probe_states = probe_states;
  auto bytes = exporter::export_actor(a);
  if (!bytes.ok()) return Status{bytes.status().code(), "export of version " + std::to_string(version) + ": " + bytes.status().message()};
  char name[64];
  std::snprintf(name, sizeof name, "/models/actor_v%06ld.onnx", version);
  ExportedModel e{cfg.out_dir + name, version, updates, 0.0, std::move(bytes).value(), hash_to_hex(cfg.spec.hash())};
  // The vehicle's own checks (load, contract, golden self-test) before the
  // file exists: a model that fails them is neither written nor published.
  auto model = CompiledModel::load_bytes({reinterpret_cast<const std::uint8_t*>(e.onnx.data()), e.onnx.size()});
  if (!model.ok()) return Status{model.status().code(), "version " + std::to_string(version) + " fails its own checks, not written: " + model.status().message()};
  PlannerConfig checks;
  checks.spec = cfg.spec;
  checks.action = cfg.action;
  if (auto planner = Planner::create(*model, checks); !planner.ok())
    return Status{planner.status().code(), "version " + std::to_string(version) + " fails its own checks, not written: " + planner.status().message()};
  for (const std::string& path : {e.path, cfg.out_dir + "/actor.onnx"})
    if (Status s = files::write_file_atomic(path, e.onnx); !s.ok()) return s;
  if (!cfg.validation.empty()) {
    auto summary = eval::evaluate_model(*model, cfg.validation, cfg.validate_with_shield);
    if (!summary.ok()) return Status{summary.status().code(), "validation of " + e.path + ": " + summary.status().message()};
    e.eval_success = summary->success_rate;
  }
  return e;
}

}  // namespace agv::service
