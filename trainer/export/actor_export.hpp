#pragma once
// Exports an actor network as the ONNX file vehicles load: the MLP plus the
// contract metadata (state-spec hash, tentacles, action decode, version,
// training step) and a golden input/output pair computed by the trainer's
// own forward pass, which the vehicle reproduces before trusting the model.
#include <cstdint>
#include <string>
#include <vector>

#include "agv/action.hpp"
#include "agv/state_spec.hpp"
#include "export/mlp_onnx.hpp"

namespace agv::exporter {

struct ActorExport {
  std::vector<DenseLayer> layers;
  StateSpec spec;
  ActionDecodeConfig action;
  std::int64_t model_version = 1;
  std::int64_t training_step = 0;
  std::map<std::string, std::string> extra_metadata;  // e.g. algorithm, seed
};

// A fixed, non-trivial state vector for the golden pair.
Eigen::VectorXf golden_state(int size);

Result<std::string> export_actor(const ActorExport& a);

}  // namespace agv::exporter
