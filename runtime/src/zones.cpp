#include "agv/zones.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace agv {
namespace {

constexpr double kStraight = 1e-9;  // |curvature| below this is a straight band
constexpr double kTwoPi = 2.0 * M_PI;

// Arcs are handled as left turns: a right turn is the mirror image in y.
Vec2 mirror_if_right(double curvature, Vec2 p) { return curvature < 0 ? Vec2{p.x, -p.y} : p; }

// Geometry of a left-turning band: centre C = (0, R), annulus radii [a, b],
// swept angle phi_max. Polar angle psi is measured counter-clockwise from the
// start point o = (0, 0), which sits at -pi/2 around C.
struct ArcBand {
  double radius, inner, outer, phi_max;
  Vec2 center;

  ArcBand(double abs_curvature, const Band& band) {
    radius = 1.0 / abs_curvature;
    inner = std::max(0.0, radius - 0.5 * band.width);
    outer = radius + 0.5 * band.width;
    phi_max = std::min(kTwoPi, band.length / radius);
    center = {0.0, radius};
  }
  // psi in (-pi, pi] of point p.
  double angle_of(Vec2 p) const {
    const Vec2 u = p - center;
    return std::atan2(u.x, -u.y);
  }
  // Free length from the first angle in [0, 2pi) at which the band is touched.
  double length_from_angle(double psi, const Band& band) const {
    return psi > phi_max ? band.length : std::min(band.length, psi * radius);
  }
};

double wrap_positive(double psi) { return psi < 0 ? psi + kTwoPi : psi; }

double circle_straight(const Band& band, const Circle& c) {
  const double half = 0.5 * band.width;
  const double dy = std::abs(c.center.y) - half;
  double reach;  // half the x-extent of disk n strip, at its widest
  if (dy <= 0) reach = c.radius;
  else if (dy <= c.radius) reach = std::sqrt(c.radius * c.radius - dy * dy);
  else return band.length;
  if (c.center.x + reach < 0) return band.length;  // entirely behind
  return std::clamp(c.center.x - reach, 0.0, band.length);
}

double circle_arc(const ArcBand& arc, const Band& band, const Circle& c) {
  const double rho = norm(c.center - arc.center), r = c.radius;
  if (rho - r > arc.outer || rho + r < arc.inner) return band.length;
  // Half angular extent delta of disk n annulus as seen from C: it is bounded
  // by the tangent lines when the tangent points lie inside the annulus, else
  // by the inner or outer circle (law of cosines).
  auto half_angle_at = [&](double radius_circle) {
    if (radius_circle <= 0.0) return M_PI;
    const double cosd = (radius_circle * radius_circle + rho * rho - r * r) / (2.0 * radius_circle * rho);
    return std::acos(std::clamp(cosd, -1.0, 1.0));
  };
  double delta;
  if (rho <= r) {
    delta = (r - rho >= arc.inner) ? M_PI : half_angle_at(arc.inner);
  } else {
    const double tangent = std::sqrt(rho * rho - r * r);
    if (tangent < arc.inner) delta = half_angle_at(arc.inner);
    else if (tangent > arc.outer) delta = half_angle_at(arc.outer);
    else delta = std::asin(r / rho);
  }
  const double psi = arc.angle_of(c.center);
  double first;
  if (delta >= M_PI || (psi - delta <= 0 && psi + delta >= 0)) first = 0.0;
  else first = wrap_positive(psi - delta);
  return arc.length_from_angle(first, band);
}

double segment_straight(const Band& band, const Segment& s) {
  const Box box{0.0, band.length, -0.5 * band.width, 0.5 * band.width};
  const auto clip = clip_segment_to_box(s.a, s.b, box);
  if (!clip) return band.length;
  const Vec2 d = s.b - s.a;
  return std::min(s.a.x + clip->t0 * d.x, s.a.x + clip->t1 * d.x);
}

double segment_arc(const ArcBand& arc, const Band& band, const Segment& s) {
  // The band's rear cross-section (x = 0) touching the segment means contact now.
  const Segment rear{{0.0, arc.radius - arc.outer}, {0.0, arc.radius - arc.inner}};
  if (clip_segment_to_box(s.a, s.b, Box{0.0, 0.0, rear.a.y, rear.b.y})) return 0.0;
  // Seen from C the polar angle is monotone along a line, so the first angle of
  // segment n annulus is at an endpoint inside the annulus or a crossing of
  // the inner or outer circle.
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](Vec2 p) { best = std::min(best, wrap_positive(arc.angle_of(p))); };
  for (Vec2 p : {s.a, s.b}) {
    const double d = norm(p - arc.center);
    if (d >= arc.inner && d <= arc.outer) consider(p);
  }
  Vec2 crossing[2];
  for (double radius_circle : {arc.inner, arc.outer}) {
    if (radius_circle <= 0.0) continue;
    const int count = segment_circle_crossings(s, arc.center, radius_circle, crossing);
    for (int i = 0; i < count; ++i) consider(crossing[i]);
  }
  return std::isfinite(best) ? arc.length_from_angle(best, band) : band.length;
}

// The diamond pseudo-angle of (x, y) is 1 - x/(|x|+|y|) for y >= 0, else
// 3 + x/(|x|+|y|): in [0, 4) and monotone in atan2(y, x) over [0, 2pi), so the
// vectorized loop can take its minimum without trigonometry. This inverts it.
double angle_from_pseudo(double p) {
  const double r = p <= 2.0 ? 1.0 - p : p - 3.0;
  const double y = p <= 2.0 ? 1.0 - std::abs(r) : -(1.0 - std::abs(r));
  return wrap_positive(std::atan2(y, r));
}

}  // namespace

Status ZoneConfig::validate() const {
  for (const Band* b : {&collision, &warning}) {
    if (!(b->width > 0) || !(b->length > 0) || !std::isfinite(b->width) || !std::isfinite(b->length))
      return {StatusCode::invalid_argument, "zone width and length must be positive and finite"};
  }
  if (warning.width < collision.width || warning.length < collision.length)
    return {StatusCode::invalid_argument, "the warning zone D_b must contain the collision zone D_s"};
  return Status::Ok();
}

double free_length(double curvature, const Band& band, const Circle& obstacle) {
  const Circle c{mirror_if_right(curvature, obstacle.center), obstacle.radius};
  if (std::abs(curvature) < kStraight) return circle_straight(band, c);
  return circle_arc(ArcBand(std::abs(curvature), band), band, c);
}

double free_length(double curvature, const Band& band, const Segment& edge) {
  const Segment s{mirror_if_right(curvature, edge.a), mirror_if_right(curvature, edge.b)};
  if (std::abs(curvature) < kStraight) return segment_straight(band, s);
  return segment_arc(ArcBand(std::abs(curvature), band), band, s);
}

ZoneFreeLengths free_lengths(double curvature, const ZoneConfig& zones,
                             std::span<const float> xs, std::span<const float> ys) {
  using Array = Eigen::Map<const Eigen::ArrayXf>;
  const Array x(xs.data(), static_cast<Eigen::Index>(xs.size()));
  const Array y_raw(ys.data(), static_cast<Eigen::Index>(ys.size()));
  const float sign = curvature < 0 ? -1.0f : 1.0f;
  const float inf = std::numeric_limits<float>::infinity();
  const Band bands[2] = {zones.collision, zones.warning};
  double out[2];

  if (std::abs(curvature) < kStraight) {
    for (int i = 0; i < 2; ++i) {
      const float half = static_cast<float>(0.5 * bands[i].width);
      const float len = static_cast<float>(bands[i].length);
      const float best = ((y_raw.abs() <= half) && (x >= 0.0f) && (x <= len)).select(x, inf).minCoeff();
      out[i] = std::min<double>(best, bands[i].length);
    }
    return {out[0], out[1]};
  }

  const float radius = static_cast<float>(1.0 / std::abs(curvature));
  // Relative to C = (0, R), rotated so the start point o has angle 0:
  // (X, Y) = (R - y, x).
  const auto px = radius - sign * y_raw;
  const auto py = x;
  const auto d2 = px.square() + py.square();
  const auto pseudo = (py >= 0.0f).select(1.0f - px / (px.abs() + py.abs()), 3.0f + px / (px.abs() + py.abs()));
  for (int i = 0; i < 2; ++i) {
    const ArcBand arc(std::abs(curvature), bands[i]);
    const float a2 = static_cast<float>(arc.inner * arc.inner), b2 = static_cast<float>(arc.outer * arc.outer);
    const float best = ((d2 >= a2) && (d2 <= b2)).select(pseudo, inf).minCoeff();
    out[i] = std::isfinite(best) ? arc.length_from_angle(angle_from_pseudo(best), bands[i]) : bands[i].length;
  }
  return {out[0], out[1]};
}

}  // namespace agv
