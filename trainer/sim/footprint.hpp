#pragma once
// The AGV body D_r: a rectangle L_r x W_r centred on o, and exact overlap
// tests against round obstacles, edge segments and other bodies.
#include <array>

#include "agv/geometry.hpp"

namespace agv::sim {

struct Footprint {
  double length = 0.6;  // L_r [m]
  double width = 0.4;   // W_r [m]

  Box body_box() const { return {-0.5 * length, 0.5 * length, -0.5 * width, 0.5 * width}; }
  // The four sides in the world frame for a body at `pose`.
  std::array<Segment, 4> sides(const Pose2& pose) const;
};

bool overlaps(const Footprint& f, const Pose2& pose, const Circle& c);
bool overlaps(const Footprint& f, const Pose2& pose, const Segment& s);
bool overlaps(const Footprint& a, const Pose2& pa, const Footprint& b, const Pose2& pb);

}  // namespace agv::sim
