#pragma once
// Everything a vehicle checks before a received model may drive, in order:
// size bound, SHA-256 of the bytes, a trusted signer and a valid Ed25519
// signature, a version above the current one (no downgrade, no replay), the
// state-spec hash, that the ONNX loads and validates (this refuses
// non-finite weights), the contract metadata (tentacles, action decode), and
// that the model reproduces its golden self-test pair. Only then is a
// Planner built for it, off the control thread.
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "agv/dds/model_slot.hpp"
#include "agv/dds/policy_signature.hpp"
#include "agv/planner.hpp"

namespace agv::dds {

enum class RejectReason {
  too_large,
  bad_hash,
  unsigned_or_unknown_key,
  bad_signature,
  bad_version,  // outside [1, kMaxModelVersion], or not the agv.model_version the model itself declares
  downgrade,
  spec_mismatch,
  invalid_model,
  non_finite_weights,
  self_test_failed,  // digest or golden set (agv/model_self_test.hpp)
  out_of_range,      // a parameter beyond the model's own bound or the vehicle's limit
};
const char* to_string(RejectReason r);

struct Rejection {
  RejectReason reason;
  std::string detail;
};

struct PolicyMessage {
  PolicyHeader header;
  Signature signature{};
  std::span<const std::uint8_t> onnx;
};

struct VerifierConfig {
  std::vector<std::shared_ptr<const Ed25519Key>> trusted;  // public keys
  PlannerConfig planner;
  std::size_t max_model_bytes = 8u << 20;
};

using VerifyResult = std::variant<std::unique_ptr<SlotEntry>, Rejection>;

VerifyResult verify_policy(const PolicyMessage& msg, std::uint64_t current_version, const VerifierConfig& cfg);

// The trainer's side: fill in digest, key id and signature. The header
// claims the state spec `state_spec_hash` (hash_to_hex; the model's own
// agv.state_spec_hash when pushing a file).
Result<PolicyMessage> sign_policy(std::string model_id, std::uint64_t version, std::span<const std::uint8_t> onnx,
                                  const Ed25519Key& key, const std::string& state_spec_hash);
inline Result<PolicyMessage> sign_policy(std::string model_id, std::uint64_t version, std::span<const std::uint8_t> onnx,
                                         const Ed25519Key& key, const StateSpec& spec) {
  return sign_policy(std::move(model_id), version, onnx, key, hash_to_hex(spec.hash()));
}

}  // namespace agv::dds
