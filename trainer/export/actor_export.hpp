#pragma once
// Exports an actor network as the ONNX file vehicles load: the MLP plus the
// contract metadata (state-spec hash, tentacles, action decode, version,
// training step), the self-test's golden set (export/golden_set.hpp) computed
// by the trainer's own forward pass, the parameter digest and bound, which the
// vehicle checks before trusting the model (agv/model_self_test.hpp).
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
  Eigen::MatrixXf probe_states;  // candidate golden states (state size x M), e.g. from replay; may be empty
};

Result<std::string> export_actor(const ActorExport& a);

}  // namespace agv::exporter
