#include "eval/agent_drivers.hpp"

#include "eval/evaluation.hpp"
#include "files/data_dir.hpp"
#include "policies/scripted_policies.hpp"

namespace agv::eval {
namespace {

// A simulator policy driving another AGV: builds that AGV's state from its
// own scan, pose and path, as the ego's episode runner does.
class PolicyDriver : public sim::AgentDriver {
 public:
  PolicyDriver(std::unique_ptr<policies::Policy> policy, const StateSpec& spec)
      : policy_(std::move(policy)), builder_(spec), state_(static_cast<std::size_t>(spec.size())) {}

  sim::DriveCommand drive(const sim::AgentView& v) override {
    if (!prepared_) builder_.prepare(v.path), prepared_ = true;
    if (!builder_.build({v.scan, v.pose, v.speed, &v.path, v.goal_s, v.stamp}, state_).ok()) return {};  // bad input: stop
    const policies::Command c = policy_->act({v.scan, builder_, state_, v.path, v.pose, v.goal_s, v.stamp});
    return {c.curvature, c.speed};
  }

 private:
  std::unique_ptr<policies::Policy> policy_;
  StateBuilder builder_;
  std::vector<float> state_;
  bool prepared_ = false;
};

}  // namespace

Status attach_agent_drivers(sim::Environment& env, const sim::Scenario& scenario, const std::shared_ptr<const CompiledModel>& shipped,
                            const PolicyFactory* self) {
  const StateSpec spec = sim::state_spec_for(env.config());
  for (std::size_t i = 0; i < scenario.agvs.size(); ++i) {
    const sim::AgvSpec& a = scenario.agvs[i];
    std::unique_ptr<policies::Policy> policy;
    if (a.planner == "tentacle-rule") {
      policies::TentacleRuleConfig rc;
      rc.speed = a.speed;
      policy = policies::make_tentacle_rule_policy(spec, rc);
    } else if (a.planner == "drl") {
      std::shared_ptr<const CompiledModel> model = shipped;
      if (!a.model.empty() || !model) {
        auto loaded = CompiledModel::load_file(a.model.empty() ? files::data_path("models/agv_actor.onnx") : a.model);
        if (!loaded.ok()) return Status{loaded.status().code(), "agvs[" + std::to_string(i) + "].model: " + loaded.status().message()};
        model = *loaded;
      }
      PlannerConfig pc;
      pc.spec = spec;
      pc.shield.enabled = true;  // an AGV in a workshop drives with its shield on
      auto planner = Planner::create(model, pc);
      if (!planner.ok()) return Status{planner.status().code(), "agvs[" + std::to_string(i) + "].model: " + planner.status().message()};
      policy = std::make_unique<PlannerPolicy>(std::move(planner).value());
    } else if (a.planner == "self") {
      if (!self) return Status{StatusCode::invalid_argument, "agvs[" + std::to_string(i) + "]: planner self needs a planner under evaluation"};
      auto p = (*self)();
      if (!p.ok()) return p.status();
      policy = std::move(p).value();
    } else {
      continue;  // blind
    }
    env.set_driver(i, std::make_shared<PolicyDriver>(std::move(policy), spec));
  }
  return Status::Ok();
}

}  // namespace agv::eval
