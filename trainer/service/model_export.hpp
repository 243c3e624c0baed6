#pragma once
// The export-and-evaluate step of a run: the learner's actor as the ONNX file
// vehicles load (contract metadata, golden pair), checked as a vehicle checks
// it (a model failing that is refused here: never written, never published),
// written whole to models/actor_vNNNNNN.onnx and actor.onnx, and judged on
// held-out validation scenarios by the runtime's own Planner.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "agv/action.hpp"
#include "agv/state_spec.hpp"
#include "agv/status.hpp"
#include "learn/mlp.hpp"
#include "sim/scenario.hpp"

namespace agv::service {

struct ExportedModel {
  std::string path;
  long version = 0, updates = 0;
  double eval_success = 0.0;
  std::string onnx;  // the file's bytes
  std::string state_spec_hash;  // hash_to_hex of the spec it was trained on
};

struct ModelExportConfig {
  std::string out_dir;
  StateSpec spec;
  ActionDecodeConfig action;
  // Held-out scenes every export is judged on (eval::validation_mix), empty:
  // no evaluation. Every timeout counts as a failure.
  std::vector<sim::Scenario> validation;
  bool validate_with_shield = false;  // judged as drl+shield (a run trained with env.shield), else as drl
  std::map<std::string, std::string> metadata;  // algorithm, seed, ...
};

// Version `version` of `actor` after `updates` learner updates and
// `env_steps` environment steps; `probe_states` (state size x M, e.g. from the
// replay buffer) are the candidates for its golden set.
Result<ExportedModel> export_and_evaluate(const ModelExportConfig& cfg, const learn::Mlp& actor, long version, long updates,
                                          std::uint64_t env_steps, const Eigen::MatrixXf& probe_states = {});

}  // namespace agv::service
