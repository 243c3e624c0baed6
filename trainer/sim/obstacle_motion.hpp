#pragma once
// How an obstacle moves, as a workshop has them: standing (a pallet), at a
// constant velocity (vx, vy), or along waypoints at a walking or driving
// speed (a person crossing the aisle, a cart along it), starting at
// `start_time` and either stopping at the last waypoint or, with `loop`,
// returning to its start and going round again; people may yield.
#include <vector>

#include "agv/vec2.hpp"

namespace agv::sim {

struct ObstacleMotion {
  Vec2 velocity;                // [m/s], the constant-velocity form
  std::vector<Vec2> waypoints;  // the path form: from the start position through these
  double speed = 0.0;           // [m/s] along the waypoints
  double start_time = 0.0;      // [s] still until then
  bool loop = false;
  // A person: waits while the next step would bring it within 0.1 m of an
  // AGV (people do not walk into a vehicle), then goes on where it stopped.
  // The AGV must still never drive into it.
  bool yields = false;

  bool moves() const { return velocity.x != 0.0 || velocity.y != 0.0 || (!waypoints.empty() && speed > 0.0); }
  // Where an obstacle that started at `start` is `t` seconds into the episode.
  Vec2 position_at(Vec2 start, double t) const;
};

}  // namespace agv::sim
