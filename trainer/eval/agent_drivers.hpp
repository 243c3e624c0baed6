#pragma once
// Planners for the other AGVs of a scene (sim/agent_driver.hpp): each
// scenario AGV whose `planner` is tentacle-rule or drl gets its own policy
// and state builder, fed by its own laser. Blind ones stay as they are.
#include <memory>
#include <string>
#include <vector>

#include <functional>

#include "agv/onnx_model.hpp"
#include "policies/policy.hpp"
#include "sim/environment.hpp"

namespace agv::eval {

// A fresh policy per episode (or per AGV): what `agv eval --planner` names.
using PolicyFactory = std::function<Result<std::unique_ptr<policies::Policy>>()>;

// `shipped_model`: the actor for drl AGVs that name no `model` (may be null
// when no AGV needs it). `self`: the planner under evaluation, for AGVs whose
// planner is "self" (refused when null).
Status attach_agent_drivers(sim::Environment& env, const sim::Scenario& scenario,
                            const std::shared_ptr<const CompiledModel>& shipped_model = nullptr, const PolicyFactory* self = nullptr);

// The shipped actor, loaded once for a whole suite, when one of its drl AGVs
// names no model of its own; null when none does, or when it does not load
// (attach_agent_drivers then says why, naming the AGV).
std::shared_ptr<const CompiledModel> shipped_model_if_used(const std::vector<sim::Scenario>& scenarios);

}  // namespace agv::eval
