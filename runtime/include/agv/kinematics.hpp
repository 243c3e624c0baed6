#pragma once
// Unicycle kinematics: in one step the AGV drives exactly `distance` metres
// along the arc of signed `curvature` (the chosen tentacle), no integration
// error, whatever the step.
#include <cmath>

#include "agv/vec2.hpp"

namespace agv {

inline Pose2 drive_arc(const Pose2& p, double curvature, double distance) {
  const double dtheta = curvature * distance;
  double fx, fy;  // displacement in the start's body frame
  if (std::abs(dtheta) < 1e-9) {
    fx = distance;
    fy = 0.5 * dtheta * distance;  // second-order term of the series
  } else {
    fx = std::sin(dtheta) / curvature;
    fy = (1.0 - std::cos(dtheta)) / curvature;
  }
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  return {p.x + c * fx - s * fy, p.y + s * fx + c * fy, wrap_angle(p.theta + dtheta)};
}

}  // namespace agv
