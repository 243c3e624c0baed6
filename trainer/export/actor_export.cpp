#include "export/actor_export.hpp"

#include <cmath>

#include "agv/model_contract.hpp"

namespace agv::exporter {

Eigen::VectorXf golden_state(int size) {
  Eigen::VectorXf x(size);
  for (int i = 0; i < size; ++i) x(i) = static_cast<float>(0.5 + 0.5 * std::sin(1.7 * i + 0.3));
  return x;
}

Result<std::string> export_actor(const ActorExport& a) {
  if (a.layers.empty() || a.layers.front().weight.cols() != a.spec.size() || a.layers.back().weight.rows() != a.action.size())
    return Status{StatusCode::mismatch, "the actor's input and output sizes do not match the state spec and action decode"};
  MlpModel m;
  m.layers = a.layers;
  m.metadata = a.extra_metadata;
  m.metadata[metadata_keys::state_spec_hash] = hash_to_hex(a.spec.hash());
  m.metadata[metadata_keys::state_spec] = a.spec.describe();
  m.metadata[metadata_keys::tentacles] = describe_tentacles(a.spec.tentacles);
  m.metadata[metadata_keys::action_decode] = a.action.describe();
  m.metadata[metadata_keys::model_version] = std::to_string(a.model_version);
  m.metadata[metadata_keys::training_step] = std::to_string(a.training_step);
  const Eigen::VectorXf in = golden_state(a.spec.size());
  const Eigen::VectorXf out = nn::forward(a.layers, in);
  m.metadata[metadata_keys::golden_input] = format_floats({in.data(), static_cast<std::size_t>(in.size())});
  m.metadata[metadata_keys::golden_output] = format_floats({out.data(), static_cast<std::size_t>(out.size())});
  return mlp_to_onnx(m);
}

}  // namespace agv::exporter
