#pragma once
// Exact 2D primitives shared by the runtime and the simulator: ray casts,
// segment clipping against an axis-aligned box, circle/box overlap.
#include <algorithm>
#include <optional>

#include "agv/vec2.hpp"

namespace agv {

struct Circle {
  Vec2 center;
  double radius = 0.0;
};

struct Segment {
  Vec2 a;
  Vec2 b;
};

// Axis-aligned box [x_min, x_max] x [y_min, y_max] (in some local frame).
struct Box {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
};

// Whether p lies in the closed box; false for a NaN coordinate.
inline bool contains(const Box& b, Vec2 p) { return p.x >= b.x_min && p.x <= b.x_max && p.y >= b.y_min && p.y <= b.y_max; }

// The smallest box holding both.
inline Box merge(const Box& a, const Box& b) {
  return {std::min(a.x_min, b.x_min), std::max(a.x_max, b.x_max), std::min(a.y_min, b.y_min), std::max(a.y_max, b.y_max)};
}

// The smallest box of the outer frame holding `box` of the body frame `frame`.
inline Box outer_bounds(const BodyFrame& frame, const Box& box) {
  const Vec2 a = frame.world({box.x_min, box.y_min}), b = frame.world({box.x_min, box.y_max});
  const Vec2 c = frame.world({box.x_max, box.y_min}), d = frame.world({box.x_max, box.y_max});
  return {std::min({a.x, b.x, c.x, d.x}), std::max({a.x, b.x, c.x, d.x}), std::min({a.y, b.y, c.y, d.y}), std::max({a.y, b.y, c.y, d.y})};
}

// Distance t >= 0 along the unit direction `dir` from `origin` to the first
// point of the circle's boundary; nullopt when the ray misses. A ray that
// starts inside the circle hits at t = 0 (the sensor is inside an obstacle).
std::optional<double> ray_circle(Vec2 origin, Vec2 dir, const Circle& c);

// Distance t >= 0 along the unit direction `dir` to segment `s`; nullopt on a
// miss or when the ray is parallel to the segment.
std::optional<double> ray_segment(Vec2 origin, Vec2 dir, const Segment& s);

// Parameter interval [t0, t1] (0 <= t0 <= t1 <= 1) of a + t (b - a) inside the
// closed box (Liang-Barsky clipping); nullopt when the segment misses the box.
struct Interval {
  double t0 = 0.0, t1 = 0.0;
};
std::optional<Interval> clip_segment_to_box(Vec2 a, Vec2 b, const Box& box);

// The point of the closed segment nearest p, and its Euclidean distance to p.
Vec2 closest_point_on_segment(Vec2 p, const Segment& s);
double distance_to_segment(Vec2 p, const Segment& s);

// True when the closed disk and the closed box share a point.
bool circle_overlaps_box(const Circle& c, const Box& box);

}  // namespace agv
