#include "agv/dds/policy_subscriber.hpp"

#include <chrono>
#include <cstring>

#include "agv/dds/topics.hpp"

namespace agv::dds {
namespace {

void copy_string(char* dst, std::size_t cap, const std::string& s) {
  const std::size_t n = std::min(cap - 1, s.size());
  std::memcpy(dst, s.data(), n);
  dst[n] = '\0';
}

// Fixed-size string fields from the wire may lack their terminator.
std::string read_string(const char* src, std::size_t cap) { return std::string(src, strnlen(src, cap)); }

}  // namespace

PolicySubscriber::PolicySubscriber(const SubscriberConfig& cfg, ModelSlot& slot, std::function<void(const PolicyEvent&)> on_event)
    : cfg_(cfg), slot_(slot), on_event_(std::move(on_event)) {}

Result<std::unique_ptr<PolicySubscriber>> PolicySubscriber::start(const SubscriberConfig& cfg, ModelSlot& slot,
                                                                  std::function<void(const PolicyEvent&)> on_event) {
  std::unique_ptr<PolicySubscriber> s(new PolicySubscriber(cfg, slot, std::move(on_event)));
  AGV_ASSIGN_OR_RETURN(s->participant_, make_participant(cfg.domain));
  AGV_ASSIGN_OR_RETURN(s->policy_,
                       open_endpoint(s->participant_, &agv_msg_PolicyUpdate_desc, kPolicyTopic, TopicKind::latest_state, Role::reader));
  AGV_ASSIGN_OR_RETURN(s->status_,
                       open_endpoint(s->participant_, &agv_msg_VehicleStatus_desc, kVehicleTopic, TopicKind::latest_state, Role::writer));
  AGV_ASSIGN_OR_RETURN(s->waitset_, ReaderWaitset::create(s->participant_, s->policy_.entity));
  s->publish_status(nullptr);
  s->thread_ = std::thread([p = s.get()] { p->loop(); });
  return s;
}

PolicySubscriber::~PolicySubscriber() {
  stop_.store(true);
  waitset_.wake();
  if (thread_.joinable()) thread_.join();
}

void PolicySubscriber::loop() {
  while (!stop_.load()) {
    waitset_.wait(DDS_MSECS(500));
    if (stop_.load()) break;
    take_each<agv_msg_PolicyUpdate, 4>(policy_.entity, [this](const agv_msg_PolicyUpdate& m) { handle(m); });
    slot_.reclaim();
  }
}

void PolicySubscriber::handle(const agv_msg_PolicyUpdate& m) {
  const auto t0 = std::chrono::steady_clock::now();
  PolicyMessage msg;
  msg.header.model_id = read_string(m.model_id, sizeof m.model_id);
  msg.header.version = m.version;
  msg.header.state_spec_hash = read_string(m.state_spec_hash, sizeof m.state_spec_hash);
  std::memcpy(msg.header.digest.data(), m.sha256, 32);
  msg.header.key_id = read_string(m.key_id, sizeof m.key_id);
  std::memcpy(msg.signature.data(), m.signature, 64);
  msg.onnx = {m.onnx._buffer, m.onnx._length};
  VerifyResult r = verify_policy(msg, slot_.model_version(), cfg_.verifier);
  PolicyEvent ev;
  ev.version = m.version;
  ev.model_id = msg.header.model_id;
  if (auto* entry = std::get_if<std::unique_ptr<SlotEntry>>(&r)) {
    slot_.publish(std::move(*entry));
    ev.accepted = true;
    accepted_.fetch_add(1);
  } else {
    const Rejection& rej = std::get<Rejection>(r);
    ev.reason = rej.reason;
    ev.detail = rej.detail;
    rejected_.fetch_add(1);
  }
  ev.verify_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  publish_status(ev.accepted ? nullptr : &ev);
  if (on_event_) on_event_(ev);
}

void PolicySubscriber::publish_status(const PolicyEvent* last_rejection) {
  if (last_rejection) {
    last_reason_ = to_string(last_rejection->reason);
    last_detail_ = last_rejection->detail;
  }
  agv_msg_VehicleStatus s{};
  copy_string(s.vehicle_id, sizeof s.vehicle_id, cfg_.vehicle_id);
  s.model_version = slot_.model_version();
  s.accepted = accepted_.load();
  s.rejected = rejected_.load();
  copy_string(s.last_rejection_reason, sizeof s.last_rejection_reason, last_reason_);
  copy_string(s.last_rejection_detail, sizeof s.last_rejection_detail, last_detail_);
  dds_write(status_.entity.get(), &s);
}

}  // namespace agv::dds
