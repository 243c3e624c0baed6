#pragma once
// The global route on a map: A* over a coarse grid of the map's free space,
// inflated by the AGV's radius (a cell is open when its clearance is at
// least `robot_radius`) and with a cost that grows near walls, as Nav2's
// inflation layer does, so routes keep to the middle of aisles narrower
// than twice `preferred_clearance`.
//
// step cost = length * (1 + clearance_weight * max(0, 1 - clearance / preferred_clearance))
//
// The heuristic (straight-line distance) never overestimates, so the route
// is the cheapest one on the grid. 8-connected; diagonal steps may not cut a
// blocked corner.
#include <string>
#include <vector>

#include "maps/map_world.hpp"

namespace agv::maps {

struct GridPlannerConfig {
  double cell = 0.1;                 // [m] planning grid (never finer than the map, and at most 16 million cells)
  double robot_radius = 0.4;         // [m] clearance every route cell keeps (the 0.6 x 0.4 m body's half diagonal is 0.36)
  double preferred_clearance = 1.0;  // [m]
  double clearance_weight = 4.0;

  Status validate() const;
};

// "(x, y)" to the centimetre, for messages.
std::string point_text(Vec2 p);

// Points from `from` to `to` (both included, exactly), one per grid cell
// passed. A clear error when either end is blocked or there is no route.
Result<std::vector<Vec2>> plan_grid_path(const MapWorld& world, Vec2 from, Vec2 to, const GridPlannerConfig& cfg = {});

}  // namespace agv::maps
