#pragma once
// Completion of a local avoidance, the paper's eq. (1). With the target
// p_target on the global path and g = p'_target - p_target the path direction
// there, the AGV at o (previously at o_prev) is done when
//   xi_0 . g > 0      with xi_0 = o - p_target  (it has reached or crossed the target)
//   delta_xi . g > 0  with delta_xi = o - o_prev (and is moving along the path)
// so a target that lies on an obstacle still completes, and an AGV that
// drifts back over the line does not.
#include "agv/vec2.hpp"

namespace agv::sim {

inline bool avoidance_complete(Vec2 o, Vec2 o_prev, Vec2 p_target, Vec2 g) {
  return dot(o - p_target, g) > 0.0 && dot(o - o_prev, g) > 0.0;
}

}  // namespace agv::sim
