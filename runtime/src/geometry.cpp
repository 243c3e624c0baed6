#include "agv/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace agv {

std::optional<double> ray_circle(Vec2 origin, Vec2 dir, const Circle& c) {
  // |origin + t dir - center|^2 = r^2  ->  t^2 - 2 b t + q = 0.
  const Vec2 oc = c.center - origin;
  const double b = dot(oc, dir);
  const double q = norm2(oc) - c.radius * c.radius;
  if (q <= 0.0) return 0.0;           // origin inside or on the circle
  if (b <= 0.0) return std::nullopt;  // circle behind the ray
  const double disc = b * b - q;
  if (disc < 0.0) return std::nullopt;
  return b - std::sqrt(disc);
}

std::optional<double> ray_segment(Vec2 origin, Vec2 dir, const Segment& s) {
  const Vec2 e = s.b - s.a;
  const double denom = cross(dir, e);
  if (std::abs(denom) < 1e-15) return std::nullopt;
  const Vec2 w = s.a - origin;
  const double t = cross(w, e) / denom;   // along the ray
  const double u = cross(w, dir) / denom; // along the segment
  if (t < 0.0 || u < 0.0 || u > 1.0) return std::nullopt;
  return t;
}

std::optional<Interval> clip_segment_to_box(Vec2 a, Vec2 b, const Box& box) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  // Each slab p t <= q (Liang-Barsky).
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {a.x - box.x_min, box.x_max - a.x, a.y - box.y_min, box.y_max - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return std::nullopt;  // parallel and outside
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) t0 = std::max(t0, r);
    else t1 = std::min(t1, r);
    if (t0 > t1) return std::nullopt;
  }
  return Interval{t0, t1};
}

Vec2 closest_point_on_segment(Vec2 p, const Segment& s) {
  const Vec2 d = s.b - s.a;
  const double len2 = norm2(d);
  const double t = len2 > 0 ? std::clamp(dot(p - s.a, d) / len2, 0.0, 1.0) : 0.0;
  return s.a + t * d;
}

double distance_to_segment(Vec2 p, const Segment& s) { return norm(p - closest_point_on_segment(p, s)); }

bool circle_overlaps_box(const Circle& c, const Box& box) {
  const double nx = std::clamp(c.center.x, box.x_min, box.x_max);
  const double ny = std::clamp(c.center.y, box.y_min, box.y_max);
  const double dx = c.center.x - nx, dy = c.center.y - ny;
  return dx * dx + dy * dy <= c.radius * c.radius;
}

}  // namespace agv
