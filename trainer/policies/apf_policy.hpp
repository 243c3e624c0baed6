#pragma once
// An artificial potential field planner, the paper's foil: attraction to the
// path target p_target, repulsion from every laser return and from both aisle
// edges within an influence distance (Khatib's 1/d - 1/d0 gradient), and a
// steering law that turns the resulting force direction into a curvature
// (proportional on the heading error, limited to the tightest tentacle).
//
// The gains were set by hand on a few runs of the paper scenarios and of
// validation seeds (set 0, not the reported ones) until it passed both paper
// scenarios without oscillating into the walls; no systematic search.
#include "agv/state_spec.hpp"
#include "policies/policy.hpp"

namespace agv::policies {

struct ApfConfig {
  double speed = 0.5;
  double attraction = 1.0;      // gain of the unit vector to p_target
  double repulsion = 0.06;      // obstacle gain
  double edge_repulsion = 0.04; // aisle-edge gain
  double influence = 1.2;       // d0 [m]: no repulsion beyond
  double heading_gain = 2.0;    // curvature per radian of heading error [1/m/rad]
  double max_curvature = 2.0;   // 1 / R_min
  double stop_below = 0.25;     // [m] nearest return ahead closer than this: stop
};

std::unique_ptr<Policy> make_apf_policy(const StateSpec& spec, const ApfConfig& cfg);

}  // namespace agv::policies
