#include "export/actor_export.hpp"

#include <algorithm>

#include "agv/model_contract.hpp"
#include "export/golden_set.hpp"

namespace agv::exporter {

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
  const GoldenSet g = select_golden_set(a.layers, a.probe_states);
  m.metadata[metadata_keys::golden_pairs] = std::to_string(g.states.cols());
  m.metadata[metadata_keys::golden_states] = format_floats({g.states.data(), static_cast<std::size_t>(g.states.size())});
  m.metadata[metadata_keys::golden_logits] = format_floats({g.logits.data(), static_cast<std::size_t>(g.logits.size())});
  m.metadata[metadata_keys::golden_uncovered_units] = std::to_string(g.uncovered) + " of " + std::to_string(g.units);
  m.metadata[metadata_keys::parameter_digest] = hash_to_hex(parameter_digest(a.layers));
  float bound = 0.0f;
  for (const DenseLayer& L : a.layers) bound = std::max({bound, L.weight.cwiseAbs().maxCoeff(), L.bias.cwiseAbs().maxCoeff()});
  m.metadata[metadata_keys::max_abs_parameter] = format_floats({&bound, 1});
  return mlp_to_onnx(m);
}

}  // namespace agv::exporter
