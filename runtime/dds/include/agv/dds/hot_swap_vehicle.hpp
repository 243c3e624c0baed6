#pragma once
// What a vehicle needs to take signed models while it drives, in one piece:
// the slot its control loop decides with, the rollout that tries a verified
// model in shadow, promotes it, watches its probation and rolls back, and
// the subscriber that receives and verifies updates on agv/policy.
//
// The control loop: `SlotEntry* e = v.slot().acquire();` then
// `e->planner.decide(...)`, then `v.rollout().observe(d, e->planner.last_state(), collided)`.
#include <functional>
#include <memory>

#include "agv/dds/model_rollout.hpp"
#include "agv/dds/model_slot.hpp"
#include "agv/dds/policy_subscriber.hpp"

namespace agv::dds {

class HotSwapVehicle {
 public:
  // `model` must pass Planner::create with `planner` (and carry agv.model_version);
  // `subscriber.verifier.planner` is set to `planner`.
  static Result<std::unique_ptr<HotSwapVehicle>> start(std::shared_ptr<const CompiledModel> model, const PlannerConfig& planner,
                                                       SubscriberConfig subscriber, const RolloutConfig& rollout,
                                                       std::function<void(const PolicyEvent&)> on_event);

  ModelSlot& slot() { return slot_; }
  ModelRollout& rollout() { return rollout_; }
  const PolicySubscriber& subscriber() const { return *subscriber_; }

 private:
  HotSwapVehicle(std::unique_ptr<SlotEntry> initial, const PlannerConfig& planner, const RolloutConfig& rollout);

  std::shared_ptr<const CompiledModel> model_;  // the first model (the rollout's fallback)
  std::uint64_t version_;
  ModelSlot slot_;
  ModelRollout rollout_;
  std::unique_ptr<PolicySubscriber> subscriber_;  // last: stops before the rollout it feeds goes
};

}  // namespace agv::dds
