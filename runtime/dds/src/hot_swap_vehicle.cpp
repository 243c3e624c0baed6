#include "agv/dds/hot_swap_vehicle.hpp"

#include "agv/model_contract.hpp"

namespace agv::dds {

HotSwapVehicle::HotSwapVehicle(std::unique_ptr<SlotEntry> initial, const PlannerConfig& planner, const RolloutConfig& rollout)
    : model_(initial->model), version_(initial->model_version), slot_(std::move(initial)), rollout_(slot_, model_, version_, planner, rollout) {}

Result<std::unique_ptr<HotSwapVehicle>> HotSwapVehicle::start(std::shared_ptr<const CompiledModel> model, const PlannerConfig& planner,
                                                              SubscriberConfig subscriber, const RolloutConfig& rollout,
                                                              std::function<void(const PolicyEvent&)> on_event) {
  auto version = model_version_of(*model);
  if (!version.ok()) return version.status();
  auto p = Planner::create(model, planner);
  if (!p.ok()) return Status(p.error());
  std::unique_ptr<HotSwapVehicle> v(
      new HotSwapVehicle(std::make_unique<SlotEntry>(SlotEntry{*version, model, std::move(p).value(), 0}), planner, rollout));
  subscriber.verifier.planner = planner;
  auto sub = PolicySubscriber::start(subscriber, v->rollout_, std::move(on_event));
  if (!sub.ok()) return sub.status();
  v->subscriber_ = std::move(sub).value();
  return v;
}

}  // namespace agv::dds
