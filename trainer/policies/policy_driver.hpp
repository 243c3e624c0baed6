#pragma once
// A simulator policy driving another AGV of a scene (sim/agent_driver.hpp):
// builds that AGV's state from its own scan, pose and path, as the ego's
// episode runner does, and hands the policy's command to the simulator.
#include <functional>
#include <memory>
#include <vector>

#include "agv/state_builder.hpp"
#include "policies/policy.hpp"
#include "sim/agent_driver.hpp"
#include "sim/environment.hpp"

namespace agv::policies {

class PolicyDriver : public sim::AgentDriver {
 public:
  PolicyDriver(std::unique_ptr<Policy> policy, const StateSpec& spec);
  sim::DriveCommand drive(const sim::AgentView& v) override;

 private:
  std::unique_ptr<Policy> policy_;
  StateBuilder builder_;
  std::vector<float> state_;
  bool prepared_ = false;
};

// Drives the AGVs of `scenario` in `env`: blind ones stay path followers,
// tentacle-rule ones get the rule at their own speed, and every other planner
// name is `make`'s to answer (a policy, or a status naming what is wrong).
using AgentPolicyMaker = std::function<Result<std::unique_ptr<Policy>>(std::size_t agv, const sim::AgvSpec& spec)>;
Status attach_agent_policies(sim::Environment& env, const sim::Scenario& scenario, const AgentPolicyMaker& make);

}  // namespace agv::policies
