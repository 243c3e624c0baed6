#include "sim/footprint.hpp"

namespace agv::sim {

std::array<Segment, 4> Footprint::sides(const Pose2& pose) const {
  const Box b = body_box();
  const Vec2 c[4] = {to_world(pose, {b.x_max, b.y_max}), to_world(pose, {b.x_min, b.y_max}),
                     to_world(pose, {b.x_min, b.y_min}), to_world(pose, {b.x_max, b.y_min})};
  return {Segment{c[0], c[1]}, Segment{c[1], c[2]}, Segment{c[2], c[3]}, Segment{c[3], c[0]}};
}

bool overlaps(const Footprint& f, const Pose2& pose, const Circle& c) {
  return circle_overlaps_box({to_body(pose, c.center), c.radius}, f.body_box());
}

bool overlaps(const Footprint& f, const Pose2& pose, const Segment& s) {
  return clip_segment_to_box(to_body(pose, s.a), to_body(pose, s.b), f.body_box()).has_value();
}

bool overlaps(const Footprint& a, const Pose2& pa, const Footprint& b, const Pose2& pb) {
  // Two convex boxes overlap iff a side of one meets the other box (this also
  // covers one box inside the other, whose sides then lie in the outer box).
  for (const Segment& s : b.sides(pb))
    if (overlaps(a, pa, s)) return true;
  for (const Segment& s : a.sides(pa))
    if (overlaps(b, pb, s)) return true;
  return false;
}

StartOverlap start_overlap(const Footprint& body, double clearance, const Pose2& start, std::span<const Circle> obstacles,
                           const Pose2& ego, std::span<const Pose2> others) {
  using With = StartOverlap::With;
  const Footprint grown{body.length + 2.0 * clearance, body.width + 2.0 * clearance};
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    if (overlaps(grown, start, obstacles[i])) return {With::obstacle, i};
  if (overlaps(grown, start, body, ego)) return {With::ego, 0};
  for (std::size_t i = 0; i < others.size(); ++i)
    if (overlaps(grown, start, body, others[i])) return {With::agv, i};
  return {};
}

}  // namespace agv::sim
