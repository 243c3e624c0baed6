#include "eval/agent_drivers.hpp"

#include "eval/evaluation.hpp"
#include "files/data_dir.hpp"
#include "policies/policy_driver.hpp"

namespace agv::eval {

Status attach_agent_drivers(sim::Environment& env, const sim::Scenario& scenario, const std::shared_ptr<const CompiledModel>& shipped,
                            const PolicyFactory* self) {
  const StateSpec spec = sim::state_spec_for(env.config());
  const auto make = [&](std::size_t i, const sim::AgvSpec& a) -> Result<std::unique_ptr<policies::Policy>> {
    const std::string who = "agvs[" + std::to_string(i) + "]";
    if (a.planner == "self") {
      if (!self) return Status{StatusCode::invalid_argument, who + ": planner self needs a planner under evaluation"};
      return (*self)();
    }
    std::shared_ptr<const CompiledModel> model = shipped;  // drl
    if (!a.model.empty() || !model) {
      auto loaded = CompiledModel::load_file(a.model.empty() ? files::data_path("models/agv_actor.onnx") : a.model);
      if (!loaded.ok()) return Status{loaded.status().code(), who + ".model: " + loaded.status().message()};
      model = *loaded;
    }
    PlannerConfig pc;
    pc.spec = spec;
    pc.shield.enabled = true;  // an AGV in a workshop drives with its shield on
    auto planner = Planner::create(model, pc);
    if (!planner.ok()) return Status{planner.status().code(), who + ".model: " + planner.status().message()};
    return std::unique_ptr<policies::Policy>(std::make_unique<PlannerPolicy>(std::move(planner).value()));
  };
  return policies::attach_agent_policies(env, scenario, make);
}

}  // namespace agv::eval
