#pragma once
// A simulator policy driving another AGV of a scene (sim/agent_driver.hpp):
// builds that AGV's state from its own scan, pose and path, as the ego's
// episode runner does, and hands the policy's command to the simulator.
#include <memory>
#include <vector>

#include "agv/state_builder.hpp"
#include "policies/policy.hpp"
#include "sim/agent_driver.hpp"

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

}  // namespace agv::policies
