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

}  // namespace

PolicySubscriber::PolicySubscriber(const SubscriberConfig& cfg, ModelRollout& rollout, std::function<void(const PolicyEvent&)> on_event)
    : cfg_(cfg), rollout_(rollout), on_event_(std::move(on_event)) {}

Result<std::unique_ptr<PolicySubscriber>> PolicySubscriber::start(const SubscriberConfig& cfg, ModelRollout& rollout,
                                                                  std::function<void(const PolicyEvent&)> on_event) {
  std::unique_ptr<PolicySubscriber> s(new PolicySubscriber(cfg, rollout, std::move(on_event)));
  AGV_ASSIGN_OR_RETURN(s->participant_, make_participant(cfg.domain));
  AGV_ASSIGN_OR_RETURN(s->policy_,
                       open_endpoint(s->participant_, &agv_msg_PolicyUpdate_desc, kPolicyTopic, TopicKind::latest_state, Role::reader));
  AGV_ASSIGN_OR_RETURN(s->status_,
                       open_endpoint(s->participant_, &agv_msg_VehicleStatus_desc, kVehicleTopic, TopicKind::latest_state, Role::writer));
  AGV_ASSIGN_OR_RETURN(s->waitset_, ReaderWaitset::create(s->participant_, s->policy_.entity));
  rollout.set_listener([p = s.get()](const RolloutEvent& r) {
    PolicyEvent e;
    e.kind = r.kind;
    e.version = r.version;
    e.active_version = r.active_version;
    e.model_id = p->model_id_;
    e.detail = r.detail;
    e.shadow = r.shadow;
    p->report(e);
  });
  s->publish_status();
  s->thread_ = std::thread([p = s.get()] { p->loop(); });
  return s;
}

PolicySubscriber::~PolicySubscriber() {
  stop_.store(true);
  waitset_.wake();
  if (thread_.joinable()) thread_.join();
  rollout_.set_listener({});
}

void PolicySubscriber::loop() {
  // Wakes on an update, and every 50 ms to move the rollout on (shadow
  // trials, probation) and to free retired models.
  while (!stop_.load()) {
    waitset_.wait(DDS_MSECS(50));
    if (stop_.load()) break;
    take_each<agv_msg_PolicyUpdate, 4>(policy_.entity, [this](const agv_msg_PolicyUpdate& m) { handle(m); });
    rollout_.poll();
    rollout_.slot().reclaim();
  }
}

void PolicySubscriber::handle(const agv_msg_PolicyUpdate& m) {
  const auto t0 = std::chrono::steady_clock::now();
  PolicyMessage msg;
  msg.header.model_id = wire_text(m.model_id);
  msg.header.version = m.version;
  msg.header.state_spec_hash = wire_text(m.state_spec_hash);
  std::memcpy(msg.header.digest.data(), m.sha256, 32);
  msg.header.key_id = wire_text(m.key_id);
  std::memcpy(msg.signature.data(), m.signature, 64);
  msg.onnx = {m.onnx._buffer, m.onnx._length};
  // Versions at or below the highest one offered are downgrades, so a model
  // refused from shadow or rolled back is never taken again.
  VerifyResult r = verify_policy(msg, rollout_.highest_version(), cfg_.verifier);
  auto* entry = std::get_if<std::unique_ptr<SlotEntry>>(&r);
  if (!entry) {
    const Rejection& rej = std::get<Rejection>(r);
    PolicyEvent ev;
    ev.version = m.version;
    ev.active_version = rollout_.active_version();
    ev.model_id = msg.header.model_id;
    ev.reason = rej.reason;
    ev.detail = rej.detail;
    ev.verify_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    rejected_.fetch_add(1);
    report(ev);
    return;
  }
  accepted_.fetch_add(1);
  model_id_ = msg.header.model_id;
  rollout_.offer(std::move(*entry));  // reports model_shadow (or model_promoted without a trial)
}

void PolicySubscriber::report(const PolicyEvent& e) {
  last_event_ = to_string(e.kind);
  last_event_version_ = e.version;
  if (e.kind == ModelEventKind::rejected) last_reason_ = to_string(e.reason), last_detail_ = e.detail;
  if (e.kind == ModelEventKind::refused) last_reason_ = "shadow", last_detail_ = e.detail;
  if (e.kind == ModelEventKind::rolled_back) last_reason_ = "probation", last_detail_ = e.detail;
  publish_status();
  if (on_event_) on_event_(e);
}

void PolicySubscriber::publish_status() {
  agv_msg_VehicleStatus s{};
  copy_string(s.vehicle_id, sizeof s.vehicle_id, cfg_.vehicle_id);
  s.model_version = rollout_.active_version();
  s.shadow_version = rollout_.shadow_version();
  s.accepted = accepted_.load();
  s.rejected = rejected_.load();
  s.promoted = rollout_.promoted();
  s.refused = rollout_.refused();
  s.rolled_back = rollout_.rolled_back();
  copy_string(s.last_event, sizeof s.last_event, last_event_);
  s.last_event_version = last_event_version_;
  copy_string(s.last_rejection_reason, sizeof s.last_rejection_reason, last_reason_);
  copy_string(s.last_rejection_detail, sizeof s.last_rejection_detail, last_detail_);
  dds_write(status_.entity.get(), &s);
}

}  // namespace agv::dds
