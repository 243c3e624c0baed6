#pragma once
// Scans for tests: what the spec's laser at a pose sees of a few circles
// (exact ray casts, no noise; no return: infinity).
#include <cmath>
#include <limits>
#include <vector>

#include "agv/geometry.hpp"
#include "agv/state_spec.hpp"

namespace agv::testing {

inline std::vector<float> scan_of(const LaserConfig& l, const Pose2& pose, const std::vector<Circle>& circles) {
  std::vector<float> r(l.beams, std::numeric_limits<float>::infinity());
  const Vec2 origin = to_world(pose, l.mount);
  for (int i = 0; i < l.beams; ++i) {
    const double a = pose.theta + l.angle(i);
    for (const Circle& c : circles)
      if (auto t = ray_circle(origin, {std::cos(a), std::sin(a)}, c); t && *t < r[i]) r[i] = static_cast<float>(*t);
  }
  return r;
}

}  // namespace agv::testing
