#include "policies/policy_driver.hpp"

namespace agv::policies {

PolicyDriver::PolicyDriver(std::unique_ptr<Policy> policy, const StateSpec& spec)
    : policy_(std::move(policy)), builder_(spec), state_(static_cast<std::size_t>(spec.size())) {}

sim::DriveCommand PolicyDriver::drive(const sim::AgentView& v) {
  if (!prepared_) builder_.prepare(v.path), prepared_ = true;
  if (!builder_.build({v.scan, v.pose, v.speed, &v.path, v.goal_s, v.stamp}, state_).ok()) return {};  // bad input: stop
  const Command c = policy_->act({v.scan, builder_, state_, v.path, v.pose, v.goal_s, v.stamp});
  return {c.curvature, c.speed};
}

}  // namespace agv::policies
