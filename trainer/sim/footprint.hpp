#pragma once
// The AGV body D_r: a rectangle L_r x W_r centred on o, and exact overlap
// tests against round obstacles, edge segments and other bodies.
#include <array>
#include <cstddef>
#include <span>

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

// What an AGV of `body` starting at `start`, grown by `clearance` on every
// side, would overlap: the first of `obstacles` (where they stand at the
// start), the ego's body at `ego`, or the first of the bodies at `others`,
// in that order. Scenario checks and the random generator both ask this.
struct StartOverlap {
  enum class With { nothing, obstacle, ego, agv } with = With::nothing;
  std::size_t index = 0;  // of the obstacle or the other AGV
};
StartOverlap start_overlap(const Footprint& body, double clearance, const Pose2& start, std::span<const Circle> obstacles,
                           const Pose2& ego, std::span<const Pose2> others);

}  // namespace agv::sim
