#pragma once
// Shadow mode: a verified model runs beside the active one on the live
// states for N decisions before it may drive. Both models see the same
// states; the trial counts what each would do. It is promoted only if every
// output is finite and in [-1, 1] and it would not stop, or be vetoed by the
// shield, much more often than the model in use. This catches a model that
// passes every static check yet drives badly (one that always takes the
// hardest left tentacle, with a consistent golden set), and it is refused if
// it would leave the path much more often.
//
// All three are read from the state alone, the same way for both models, so
// the comparison is fair without the scan: a veto is the free length of D_s
// of the reference tentacle nearest the chosen curvature below the braking
// distance; an off-path decision is a curvature more than
// `off_path_curvature` from the one that reaches p_target (xi_target in the
// state; pure pursuit: 2 y / (x^2 + y^2)).
//
// The states are the active model's; a candidate of another state version
// gets them in its own layout: v1 is a prefix of v2, so a v1 candidate is
// judged exactly and a v2 candidate beside a v1 model sees S_motion = 0 (a
// still world) during its trial.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "agv/onnx_model.hpp"
#include "agv/planner.hpp"

namespace agv::dds {

struct ShadowConfig {
  int decisions = 30;                 // live states per trial (3 s at 10 Hz); 0: promote at once
  double max_extra_stop_rate = 0.10;  // candidate stop rate minus the active model's, at most
  double max_extra_veto_rate = 0.10;  // likewise for (estimated) shield vetoes
  double max_extra_off_path_rate = 0.20;  // likewise for off-path decisions
  double off_path_curvature = 0.5;    // [1/m] from the curvature that reaches p_target
};

struct ShadowFigures {
  int decisions = 0;
  int candidate_stops = 0, active_stops = 0;
  int candidate_vetoes = 0, active_vetoes = 0;
  int candidate_off_path = 0, active_off_path = 0;
  int bad_outputs = 0;  // non-finite or outside [-1, 1]
};

// Single-threaded: the rollout feeds it from the subscriber's thread.
class ShadowTrial {
 public:
  ShadowTrial(std::shared_ptr<const CompiledModel> candidate, std::shared_ptr<const CompiledModel> active, const PlannerConfig& cfg,
              const ShadowConfig& shadow);

  void observe(std::span<const float> state);
  bool done() const { return figures_.bad_outputs > 0 || figures_.decisions >= shadow_.decisions; }
  // Why the candidate is refused; nullopt: promote it. Only once done().
  std::optional<std::string> refusal() const;
  const ShadowFigures& figures() const { return figures_; }

 private:
  struct Choice {
    bool ok = true, stop = false, veto = false, off_path = false;
  };
  Choice judge(Session& session, std::span<const float> state);
  std::vector<float> input_;  // the state in the judged model's layout

  PlannerConfig cfg_;
  ShadowConfig shadow_;
  Session candidate_, active_;
  std::vector<float> out_;
  ShadowFigures figures_;
};

}  // namespace agv::dds
