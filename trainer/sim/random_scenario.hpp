#pragma once
// Random training and test scenarios after the paper's Table 2: a 10 m x 2 m
// aisle, round obstacles of radius 0.5 m, the local target 5 m ahead of the
// start, and a random path, start pose and obstacle layout per seed.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/footprint.hpp"
#include "sim/scenario.hpp"

namespace agv::sim {

struct RandomScenarioConfig {
  double aisle_width = 2.0;
  double aisle_length = 10.0;     // path length [m]
  double goal_distance = 5.0;
  double obstacle_radius = 0.5;
  int obstacles_min = 1, obstacles_max = 3;
  double min_gap = 0.65;          // free width left beside every obstacle, at least on one side [m]
  double curve_probability = 0.5; // path with a gentle arc instead of straight
  double start_lateral = 0.3;     // |offset| of the start from the path, at most [m]
  double start_heading = 0.2;     // |heading error| at the start, at most [rad]
  double moving_probability = 0.0;  // chance that an obstacle moves
  double max_obstacle_speed = 0.2;  // [m/s]
  int other_agvs = 0;               // oncoming AGVs on the other side of the aisle (or ahead, see below)
  Footprint body;                   // of every AGV (EnvConfig::body): the other AGVs start clear of it
  double other_agv_speed = 0.3;
  std::vector<std::string> other_agv_planners{"blind"};  // each AGV's planner drawn from these (AgvSpec::planner)
  double same_way_probability = 0.0;  // chance that an AGV drives ahead of the ego the same way instead of oncoming
  // People and carts (waypoint obstacles, sim/obstacle_motion.hpp):
  double crossing_probability = 0.0;  // a person (r 0.3 m, 0.8-1.3 m/s) crossing the aisle ahead, from a random side
  double cart_probability = 0.0;      // a cart (r 0.4 m, 0.15-0.3 m/s) ahead, driving along the aisle the same way

  Status validate() const;
};

// Deterministic in (cfg, seed); the scenario's own seed is `seed`.
Scenario random_scenario(const RandomScenarioConfig& cfg, std::uint64_t seed);

}  // namespace agv::sim
