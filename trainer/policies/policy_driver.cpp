#include "policies/policy_driver.hpp"

#include "policies/scripted_policies.hpp"

namespace agv::policies {

PolicyDriver::PolicyDriver(std::unique_ptr<Policy> policy, const StateSpec& spec)
    : policy_(std::move(policy)), builder_(spec), state_(static_cast<std::size_t>(spec.size())) {}

sim::DriveCommand PolicyDriver::drive(const sim::AgentView& v) {
  if (!prepared_) builder_.prepare(v.path), prepared_ = true;
  if (!builder_.build({v.scan, v.pose, v.speed, &v.path, v.goal_s, v.stamp}, state_).ok()) return {};  // bad input: stop
  const Command c = policy_->act({v.scan, builder_, state_, v.path, v.pose, v.speed, v.goal_s, v.stamp});
  return {c.curvature, c.speed};
}

Status attach_agent_policies(sim::Environment& env, const sim::Scenario& scenario, const AgentPolicyMaker& make) {
  const StateSpec spec = sim::state_spec_for(env.config());
  for (std::size_t i = 0; i < scenario.agvs.size(); ++i) {
    const sim::AgvSpec& a = scenario.agvs[i];
    if (a.planner == "blind") continue;
    std::unique_ptr<Policy> policy;
    if (a.planner == "tentacle-rule") {
      policy = make_tentacle_rule_policy(spec, {.speed = a.speed});
    } else {
      auto made = make(i, a);
      if (!made.ok()) return made.status();
      policy = std::move(made).value();
    }
    env.set_driver(i, std::make_shared<PolicyDriver>(std::move(policy), spec));
  }
  return Status::Ok();
}

}  // namespace agv::policies
