#include "agv/dds/policy_publisher.hpp"

#include <chrono>
#include <cstring>
#include <thread>

#include "agv/dds/topics.hpp"

namespace agv::dds {

Result<PolicyPublisher> PolicyPublisher::create(dds_domainid_t domain) {
  PolicyPublisher p;
  AGV_ASSIGN_OR_RETURN(p.participant_, make_participant(domain));
  AGV_ASSIGN_OR_RETURN(p.policy_,
                       open_endpoint(p.participant_, &agv_msg_PolicyUpdate_desc, kPolicyTopic, TopicKind::latest_state, Role::writer));
  AGV_ASSIGN_OR_RETURN(p.status_,
                       open_endpoint(p.participant_, &agv_msg_TrainerStatus_desc, kTrainerTopic, TopicKind::latest_state, Role::writer));
  return p;
}

PolicyPublisher::~PolicyPublisher() {
  if (policy_.entity) dds_wait_for_acks(policy_.entity.get(), DDS_SECS(2));
}

Status PolicyPublisher::publish(const std::string& model_id, std::uint64_t version, std::span<const std::uint8_t> onnx,
                                const Ed25519Key& key, const StateSpec& spec, int retries) {
  auto msg = sign_policy(model_id, version, onnx, key, spec);
  if (!msg.ok()) return msg.status();
  return publish_raw(*msg, retries);
}

Status PolicyPublisher::publish_raw(const PolicyMessage& msg, int retries) {
  if (msg.onnx.size() > agv_msg_MAX_MODEL_BYTES) return {StatusCode::out_of_range, "model exceeds the wire bound of 8 MiB"};
  agv_msg_PolicyUpdate m{};
  std::strncpy(m.model_id, msg.header.model_id.c_str(), sizeof m.model_id - 1);
  m.version = msg.header.version;
  std::strncpy(m.state_spec_hash, msg.header.state_spec_hash.c_str(), sizeof m.state_spec_hash - 1);
  std::memcpy(m.sha256, msg.header.digest.data(), 32);
  std::strncpy(m.key_id, msg.header.key_id.c_str(), sizeof m.key_id - 1);
  std::memcpy(m.signature, msg.signature.data(), 64);
  m.onnx._buffer = const_cast<std::uint8_t*>(msg.onnx.data());  // dds_write only reads it
  m.onnx._length = m.onnx._maximum = static_cast<std::uint32_t>(msg.onnx.size());
  m.onnx._release = false;
  dds_return_t rc = DDS_RETCODE_OK;
  for (int attempt = 0; attempt <= retries; ++attempt) {
    rc = dds_write(policy_.entity.get(), &m);
    if (rc != DDS_RETCODE_TIMEOUT) break;
  }
  return dds_status(rc, "write policy update");
}

Status PolicyPublisher::publish_status(const std::string& trainer_id, std::uint64_t updates, std::uint64_t env_steps,
                                       std::uint64_t model_version, double eval_success) {
  agv_msg_TrainerStatus s{};
  std::strncpy(s.trainer_id, trainer_id.c_str(), sizeof s.trainer_id - 1);
  s.updates = updates;
  s.env_steps = env_steps;
  s.model_version = model_version;
  s.eval_success = eval_success;
  return dds_status(dds_write(status_.entity.get(), &s), "write trainer status");
}

bool PolicyPublisher::wait_for_readers(int count, double timeout_s) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    dds_publication_matched_status_t st;
    if (dds_get_publication_matched_status(policy_.entity.get(), &st) == DDS_RETCODE_OK && static_cast<int>(st.current_count) >= count)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace agv::dds
