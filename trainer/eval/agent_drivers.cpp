#include "eval/agent_drivers.hpp"

#include "eval/evaluation.hpp"
#include "files/data_dir.hpp"
#include "policies/policy_driver.hpp"

namespace agv::eval {
namespace {

ModelResult load_shipped_model() { return CompiledModel::load_file(files::data_path("models/agv_actor.onnx")); }

}  // namespace

std::shared_ptr<const CompiledModel> shipped_model_if_used(const std::vector<sim::Scenario>& scenarios) {
  for (const sim::Scenario& sc : scenarios)
    for (const sim::AgvSpec& a : sc.agvs)
      if (a.planner == "drl" && a.model.empty()) {
        auto loaded = load_shipped_model();
        return loaded.ok() ? *loaded : nullptr;
      }
  return nullptr;
}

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
      auto loaded = a.model.empty() ? load_shipped_model() : CompiledModel::load_file(a.model);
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
