#pragma once
// Scenarios on a map (maps/map_world.hpp): a global route planned from a
// start to a goal (A* on the inflated map, then the CHOLMOD smoother), the
// lane the runtime is given around it, and random start/goal pairs with
// obstacles and people for `agv eval --map` and training on maps.
//
// The lane: the runtime's aisle edges (D_edge) lie at +-width/2 around the
// path. On a map they are lines on the floor, not walls: width = twice the
// route's 10th-percentile clearance, within [min_aisle_width,
// max_aisle_width] (by default at most the 2 m aisle the shipped model was
// trained in). Walls closer than that are obstacles the laser sees.
#include <cstdint>
#include <memory>

#include "maps/grid_planner.hpp"
#include "sim/scenario.hpp"

namespace agv::sim {

struct MapRouteConfig {
  maps::GridPlannerConfig planner;
  double smoothing = 1.0;          // [m] smoother length for the grid route; halved until the route keeps min_clearance
  double min_clearance = 0.3;      // [m] every point of the smoothed route from walls (the body is 0.4 m wide)
  double min_aisle_width = 0.8;    // [m]
  double max_aisle_width = 2.0;    // [m]
};

// A scenario driving from `from` to `to` (the goal: the route's end).
Result<Scenario> map_route_scenario(std::shared_ptr<const maps::MapWorld> world, Vec2 from, Vec2 to, const MapRouteConfig& cfg = {});

struct RandomMapConfig {
  MapRouteConfig route;
  double min_distance = 8.0, max_distance = 25.0;  // [m] straight line from start to goal
  int obstacles_min = 0, obstacles_max = 2;         // round obstacles on the route
  double obstacle_radius = 0.3;
  double min_gap = 0.65;                            // free width beside every obstacle, on one side at least [m]
  double crossing_probability = 0.5;                // a person crossing the route somewhere (0.8-1.3 m/s)

  Status validate() const;
};

// Deterministic in (world, cfg, seed). Fails only when the map has no two
// free points far enough apart that a route joins.
Result<Scenario> random_map_scenario(std::shared_ptr<const maps::MapWorld> world, const RandomMapConfig& cfg, std::uint64_t seed);

}  // namespace agv::sim
