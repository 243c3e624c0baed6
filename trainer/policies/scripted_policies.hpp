#pragma once
// Scripted policies for the simulator: a straight-ahead driver (a test
// dummy that never avoids) and the tentacle rule, a classical reactive planner
// on the same tentacles the learned policy uses.
#include "agv/state_spec.hpp"
#include "policies/policy.hpp"

namespace agv::policies {

std::unique_ptr<Policy> make_straight_policy(double speed);

// Among the reference tentacles whose collision zone D_s is clear, take the
// one whose end (at L_D) lies closest to the path, with its heading error and
// a warning-zone contact as smaller costs; if none is clear take the one with
// the longest free D_s, and stop when even that is shorter than `stop_below`.
struct TentacleRuleConfig {
  double speed = 0.5;
  double heading_weight = 0.3;  // [m/rad]
  double warning_cost = 0.3;    // [m] for a D_b contact
  double stop_below = 0.3;      // [m]
};
std::unique_ptr<Policy> make_tentacle_rule_policy(const StateSpec& spec, const TentacleRuleConfig& cfg);

}  // namespace agv::policies
