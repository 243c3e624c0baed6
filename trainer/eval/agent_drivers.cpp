#include "eval/agent_drivers.hpp"

#include "eval/evaluation.hpp"
#include "files/data_dir.hpp"
#include "policies/policy_driver.hpp"
#include "policies/scripted_policies.hpp"

namespace agv::eval {

Status attach_agent_drivers(sim::Environment& env, const sim::Scenario& scenario, const std::shared_ptr<const CompiledModel>& shipped,
                            const PolicyFactory* self) {
  const StateSpec spec = sim::state_spec_for(env.config());
  for (std::size_t i = 0; i < scenario.agvs.size(); ++i) {
    const sim::AgvSpec& a = scenario.agvs[i];
    std::unique_ptr<policies::Policy> policy;
    if (a.planner == "tentacle-rule") {
      policy = policies::make_tentacle_rule_policy(spec, {.speed = a.speed});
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
    env.set_driver(i, std::make_shared<policies::PolicyDriver>(std::move(policy), spec));
  }
  return Status::Ok();
}

}  // namespace agv::eval
