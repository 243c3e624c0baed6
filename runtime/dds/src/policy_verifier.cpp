#include "agv/dds/policy_verifier.hpp"

#include "agv/model_contract.hpp"

namespace agv::dds {

const char* to_string(RejectReason r) {
  switch (r) {
    case RejectReason::too_large: return "too_large";
    case RejectReason::bad_hash: return "bad_hash";
    case RejectReason::unsigned_or_unknown_key: return "unsigned_or_unknown_key";
    case RejectReason::bad_signature: return "bad_signature";
    case RejectReason::bad_version: return "bad_version";
    case RejectReason::downgrade: return "downgrade";
    case RejectReason::spec_mismatch: return "spec_mismatch";
    case RejectReason::invalid_model: return "invalid_model";
    case RejectReason::non_finite_weights: return "non_finite_weights";
    case RejectReason::self_test_failed: return "self_test_failed";
    case RejectReason::out_of_range: return "out_of_range";
  }
  return "unknown";
}

namespace {

RejectReason reason_for(ModelFault f) {
  switch (f) {
    case ModelFault::invalid_model: return RejectReason::invalid_model;
    case ModelFault::non_finite_weights: return RejectReason::non_finite_weights;
    case ModelFault::contract_mismatch: return RejectReason::spec_mismatch;
    case ModelFault::self_test_failed: return RejectReason::self_test_failed;
    case ModelFault::out_of_range: return RejectReason::out_of_range;
  }
  return RejectReason::invalid_model;
}

}  // namespace

VerifyResult verify_policy(const PolicyMessage& msg, std::uint64_t current_version, const VerifierConfig& cfg) {
  const PolicyHeader& h = msg.header;
  if (msg.onnx.size() > cfg.max_model_bytes)
    return Rejection{RejectReason::too_large, std::to_string(msg.onnx.size()) + " bytes exceed " + std::to_string(cfg.max_model_bytes)};
  if (sha256(msg.onnx) != h.digest) return Rejection{RejectReason::bad_hash, "SHA-256 of the model bytes differs from the header"};
  const Ed25519Key* signer = nullptr;
  for (const auto& k : cfg.trusted)
    if (k->key_id() == h.key_id) signer = k.get();
  if (!signer) return Rejection{RejectReason::unsigned_or_unknown_key, "no trusted key with id '" + h.key_id + "'"};
  if (!signer->verify(as_bytes(signed_bytes(h)), msg.signature))
    return Rejection{RejectReason::bad_signature, "Ed25519 signature does not verify with key " + h.key_id};
  if (h.version < 1 || h.version > kMaxModelVersion)
    return Rejection{RejectReason::bad_version, "version " + std::to_string(h.version) + " outside [1, " + std::to_string(kMaxModelVersion) + "]"};
  if (h.version <= current_version)
    return Rejection{RejectReason::downgrade, "version " + std::to_string(h.version) + " is not above " + std::to_string(current_version)};
  // Any state version of this vehicle's sensor and zones (the Planner builds the model's own).
  if (!cfg.planner.spec.version_with_hash(h.state_spec_hash))
    return Rejection{RejectReason::spec_mismatch, "state spec " + h.state_spec_hash + " differs from this vehicle's " +
                                                      hash_to_hex(cfg.planner.spec.hash()) + " (and its other versions)"};
  LoadOptions opts;
  opts.max_model_bytes = cfg.max_model_bytes;
  auto model = CompiledModel::load_bytes(msg.onnx, opts);
  if (!model.ok()) return Rejection{reason_for(model.error().fault), model.error().message()};
  auto declared = model_version_of(**model);
  if (!declared.ok()) return Rejection{RejectReason::bad_version, declared.status().message()};
  if (*declared != h.version)  // a header that disagrees with its model is a careless push, or a replay under another number
    return Rejection{RejectReason::bad_version, "header version " + std::to_string(h.version) + " differs from the model's own " +
                                                    metadata_keys::model_version + " " + std::to_string(*declared)};
  // The contract and the self-test, once, inside the Planner; a pushed
  // model always takes the self-test, whatever the local config says.
  PlannerConfig checked = cfg.planner;
  checked.require_self_test = true;
  auto planner = Planner::create(*model, checked);
  if (!planner.ok()) return Rejection{reason_for(planner.error().fault), planner.error().message()};
  return std::make_unique<SlotEntry>(SlotEntry{h.version, *model, std::move(planner).value(), 0});
}

Result<PolicyMessage> sign_policy(std::string model_id, std::uint64_t version, std::span<const std::uint8_t> onnx,
                                  const Ed25519Key& key, const std::string& state_spec_hash) {
  PolicyMessage m;
  m.header = {std::move(model_id), version, state_spec_hash, sha256(onnx), key.key_id()};
  auto sig = key.sign(as_bytes(signed_bytes(m.header)));
  if (!sig.ok()) return sig.status();
  m.signature = *sig;
  m.onnx = onnx;
  return m;
}

}  // namespace agv::dds
