#pragma once
// Self-play, as the paper trains ("each AGV also serves as a dynamic barrier
// for other AGVs"): the other AGVs of a training scene that name planner
// "self" drive with the actor being trained, those that name tentacle-rule
// with the classical rule; each sees with its own laser and keeps its safety
// stop (sim/agent_driver.hpp). Blind ones follow their paths as before.
#include <functional>
#include <memory>

#include "agv/action.hpp"
#include "learn/mlp.hpp"
#include "sim/environment.hpp"
#include "sim/rng.hpp"

namespace agv::learn {

// The policy: actions (A x E) for states (S x E), in [-1, 1].
using Actor = std::function<void(const Matrix& states, Matrix& actions)>;

// The actor of the collector's current step, which its self-play AGVs share.
// `actor` null (warm-up): uniform random actions drawn from `rng`.
struct CurrentActor {
  const Actor* actor = nullptr;
  sim::Rng* rng = nullptr;
};

// Drivers for the AGVs of `scenario` in `env`; "drl" (a fixed model file) is
// for evaluation and refused here.
Status attach_training_drivers(sim::Environment& env, const sim::Scenario& scenario, const std::shared_ptr<const CurrentActor>& current,
                               const ActionDecodeConfig& action);

}  // namespace agv::learn
