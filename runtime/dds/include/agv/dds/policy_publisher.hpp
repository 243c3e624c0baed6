#pragma once
// The trainer's side of the hot-push: signs an ONNX model and writes it on
// agv/policy. A write that times out (the history is full while a large
// model is still being delivered) is retried.
#include <string>

#include "agv/dds/dds_entity.hpp"
#include "agv/dds/policy_verifier.hpp"

namespace agv::dds {

class PolicyPublisher {
 public:
  static Result<PolicyPublisher> create(dds_domainid_t domain);
  // Waits (up to 2 s) until matched vehicles acknowledged what was written,
  // so a trainer or `agv push` that exits right after its last write still
  // delivers it.
  ~PolicyPublisher();
  PolicyPublisher(PolicyPublisher&&) noexcept = default;
  PolicyPublisher& operator=(PolicyPublisher&&) noexcept = default;

  // Publishes `onnx` as `version` of `model_id`, signed with `key`.
  Status publish(const std::string& model_id, std::uint64_t version, std::span<const std::uint8_t> onnx, const Ed25519Key& key,
                 const StateSpec& spec, int retries = 5);
  // Publishes a message as given (tests use it to send tampered updates).
  Status publish_raw(const PolicyMessage& msg, int retries = 5);
  // The trainer's progress on agv/trainer (latest state per trainer id).
  Status publish_status(const std::string& trainer_id, std::uint64_t updates, std::uint64_t env_steps, std::uint64_t model_version,
                        double eval_success);
  // Waits until at least `count` readers have matched (or the timeout).
  bool wait_for_readers(int count, double timeout_s) const;

 private:
  PolicyPublisher() = default;
  Entity participant_;
  Endpoint policy_, status_;  // writers: agv/policy, agv/trainer
};

}  // namespace agv::dds
