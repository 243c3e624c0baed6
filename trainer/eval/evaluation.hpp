#pragma once
// Judging a policy the way planner users judge planners: outcomes and the
// quality of the path, over a set of scenarios.
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agv/planner.hpp"
#include "eval/agent_drivers.hpp"
#include "eval/episode.hpp"
#include "sim/random_scenario.hpp"

namespace agv::eval {

// The runtime's planner as a simulator policy: what vehicles run, unchanged.
class PlannerPolicy : public policies::Policy {
 public:
  explicit PlannerPolicy(Planner planner) : planner_(std::move(planner)) {}
  std::string name() const override { return planner_.config().shield.enabled ? "drl+shield" : "drl"; }
  policies::Command act(const policies::PolicyInput& in) override;

 private:
  Planner planner_;
};

struct EpisodeMetrics {
  sim::Outcome outcome = sim::Outcome::running;
  int steps = 0;
  double max_lateral = 0.0;     // [m] from the global path
  double rms_lateral = 0.0;     // [m]
  double min_clearance = 0.0;   // [m] body to the nearest obstacle (negative = overlap)
  double path_length = 0.0;     // [m] driven
  double path_ratio = 0.0;      // driven / global path length from start to target
  double time_s = NAN;          // to completion (successes only)
  double curvature_change = 0;  // sum of |delta curvature| over the commands [1/m]
  double rms_jerk = 0.0;        // RMS of d(v^2 kappa)/dt, lateral jerk [m/s^3]
  double return_distance = NAN; // [m] driven after passing the last obstacle until within 5 cm of the path
  bool static_collision = false; // the contact was with an obstacle that does not move
  bool at_fault_collision = false;  // a collision the ego caused (not hit while standing or moving away)
  double reward = 0.0;
  int agents_driven = 0, agents_arrived = 0, agents_with_contact = 0;  // the other AGVs that drive themselves
  int agents_at_fault = 0;  // of those with a contact, the AGVs that caused one
  bool fleet_run = false;  // run with EpisodeOptions::fleet (the others ran on if the ego succeeded)
  std::string contact_with;  // what the ego touched first ("obstacle 2", "moving obstacle 1", "agv 0", "edge", "wall"), or empty
  double contact_bearing_deg = NAN;  // where it lay from the ego's heading (sim::Contact::bearing), left > 0
  double speed_at_contact = NAN;     // [m/s] the ego drove in the step of contact (< 0: backing, 0: standing)
  // What was nearest the ego when the episode ended, and how far (from its
  // centre to an obstacle's rim or another AGV's body): why a timeout stood still.
  std::string nearest_at_end;
  double gap_at_end = NAN;  // [m]
};

EpisodeMetrics measure(const sim::Environment& initial, const EpisodeRecord& rec);
// Sets m.nearest_at_end and m.gap_at_end from the episode's last state.
void note_nearest_at_end(const sim::Environment& last, EpisodeMetrics& m);

struct EvalSummary {
  int episodes = 0;
  double success_rate = 0, collision_rate = 0, edge_rate = 0, timeout_rate = 0;
  double static_collision_rate = 0;  // the part of collision_rate against static obstacles
  double at_fault_collision_rate = 0;  // the part of collision_rate the ego caused
  double mean_max_lateral = 0, mean_rms_lateral = 0, mean_min_clearance = 0, mean_path_length = 0, mean_steps = 0;
  double mean_reward = 0;
  double mean_time_s = NAN, mean_path_ratio = NAN, mean_curvature_change = 0, mean_rms_jerk = 0, mean_return_distance = NAN;
  double decision_p50_us = 0, decision_p99_us = 0;
  // Over the other AGVs that drive themselves (NaN when there are none): the
  // share that reached its path end by the end of the episode, the share
  // that touched anything, and the share that caused a contact (drove into
  // something; the rest were hit standing by movers that do not yield).
  double agents_arrival_rate = NAN, agents_contact_rate = NAN, agents_at_fault_contact_rate = NAN;
  // With the fleet's run, over the episodes with AGVs that drive themselves:
  // of all those AGVs and the ego, the share that reached its target (the
  // ego: success; the others: their path end); NaN without.
  double fleet_arrival_rate = NAN;
  std::vector<EpisodeMetrics> per_episode;  // filled by evaluate(), in scenario order
};

EvalSummary summarize(const std::vector<EpisodeMetrics>& episodes, std::vector<double> decision_us = {});

// The planners `agv eval --planner` knows: drl, drl+shield (the model through
// agv::Planner), tentacle-rule, apf.
std::vector<std::string> planner_names();
Result<PolicyFactory> planner_factory(const std::string& name, const std::shared_ptr<const CompiledModel>& model,
                                      const sim::EnvConfig& env_cfg = {});

// Runs a fresh policy on each scenario; `records` (optional) receives each
// episode. `jobs` threads run scenarios at once: every episode runs alone
// with its own policy and environment, so everything but the decision times
// (which then share the cores) equals a serial run's, in scenario order. The
// factory is called from those threads. A failure returns the first failing
// scenario's status in scenario order.
Result<EvalSummary> evaluate(const PolicyFactory& make_policy, const std::vector<sim::Scenario>& scenarios,
                             const sim::EnvConfig& env_cfg = {}, std::vector<EpisodeRecord>* records = nullptr,
                             const EpisodeOptions& opts = {}, int jobs = 1);

// The scenarios `agv eval --scenario random` uses: seeds from 2^40 up, a
// range training never draws from (training seeds are below 2^32).
std::vector<sim::Scenario> evaluation_scenarios(const sim::RandomScenarioConfig& cfg, int episodes, std::uint64_t seed);

// Runs `model` through a fresh Planner on each scenario.
Result<EvalSummary> evaluate_model(const std::shared_ptr<const CompiledModel>& model, const std::vector<sim::Scenario>& scenarios,
                                   bool shield, const sim::EnvConfig& env_cfg = {});

}  // namespace agv::eval
