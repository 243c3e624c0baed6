#pragma once
// The vehicle's side of the hot-push: a background thread that takes policy
// updates from DDS, verifies each (policy_verifier.hpp), hands the verified
// ones to the rollout (shadow, promotion, probation, rollback:
// model_rollout.hpp), which it also drives, and reports every event and the
// vehicle's model state on the vehicle status topic. It never runs on the
// control thread; the vehicle keeps driving on the model it has whatever
// arrives.
#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "agv/dds/topics.hpp"
#include "agv/dds/model_rollout.hpp"
#include "agv/dds/policy_verifier.hpp"

namespace agv::dds {

struct PolicyEvent {
  ModelEventKind kind = ModelEventKind::rejected;
  std::uint64_t version = 0;         // the model concerned
  std::uint64_t active_version = 0;  // in use after the event
  std::string model_id;
  RejectReason reason = RejectReason::invalid_model;  // when rejected
  std::string detail;
  double verify_ms = 0.0;  // receive to verdict (rejected, shadow, promoted without a trial)
  ShadowFigures shadow;    // promoted, refused
};

struct SubscriberConfig {
  dds_domainid_t domain = 0;
  std::string vehicle_id = "vehicle";
  VerifierConfig verifier;
};

class PolicySubscriber {
 public:
  // Starts the thread. `on_event` runs on the subscriber's thread.
  static Result<std::unique_ptr<PolicySubscriber>> start(const SubscriberConfig& cfg, ModelRollout& rollout,
                                                         std::function<void(const PolicyEvent&)> on_event = {});
  ~PolicySubscriber();  // stops and joins

  std::uint64_t accepted() const { return accepted_.load(); }  // verified (then in shadow or promoted)
  std::uint64_t rejected() const { return rejected_.load(); }

 private:
  PolicySubscriber(const SubscriberConfig& cfg, ModelRollout& rollout, std::function<void(const PolicyEvent&)> on_event);
  void loop();
  void handle(const agv_msg_PolicyUpdate& m);
  void report(const PolicyEvent& e);
  void publish_status();

  SubscriberConfig cfg_;
  ModelRollout& rollout_;
  std::function<void(const PolicyEvent&)> on_event_;
  Entity participant_;
  Endpoint policy_, status_;  // reader of agv/policy, writer of agv/vehicle
  ReaderWaitset waitset_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> accepted_{0}, rejected_{0};
  std::string model_id_ = "agv_actor";  // of the last update taken
  std::string last_event_, last_reason_, last_detail_;
  std::uint64_t last_event_version_ = 0;
  std::thread thread_;
};

}  // namespace agv::dds
