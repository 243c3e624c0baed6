#pragma once
// Scripted policies for the simulator: a straight-ahead driver (a test
// dummy that never avoids) and the tentacle rule, a classical reactive planner
// on the same tentacles the learned policy uses.
#include "agv/state_spec.hpp"
#include "policies/policy.hpp"

namespace agv::policies {

std::unique_ptr<Policy> make_straight_policy(double speed);

// The classical tentacle method (von Hundelshausen et al., "Driving with
// tentacles"): drop the reference tentacles whose collision zone D_s is
// blocked, score the rest by closeness to the global path (the end of the
// tentacle at L_D: lateral offset plus heading error) and by clearance (how
// much of the warning zone D_b is free), take the best. If none is clear take
// the one with the longest free D_s; stop when even that is below `stop_below`.
struct TentacleRuleConfig {
  double speed = 0.5;
  double heading_weight = 0.3;    // [m/rad]
  double clearance_weight = 0.4;  // [m] for a D_b blocked from the start
  double stop_below = 0.3;      // [m]
};
std::unique_ptr<Policy> make_tentacle_rule_policy(const StateSpec& spec, const TentacleRuleConfig& cfg);

}  // namespace agv::policies
