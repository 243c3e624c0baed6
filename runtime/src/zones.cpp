#include "agv/zones.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "cpu_isa.hpp"

namespace agv {
namespace {

constexpr double kStraight = 1e-9;  // |curvature| below this is a straight band
constexpr double kTwoPi = 2.0 * M_PI;

// The diamond pseudo-angle of (x, y): 1 - x/(|x|+|y|) for y >= 0, else
// 3 + x/(|x|+|y|). It lies in [0, 4) and is monotone in atan2(y, x) over
// [0, 2pi), so minima can be taken without trigonometry.
double pseudo_angle(double x, double y) {
  const double r = x / (std::abs(x) + std::abs(y) + 1e-300);
  const double half = y >= 0 ? 1.0 : 3.0, side = y >= 0 ? -1.0 : 1.0;
  return half + side * r;
}
double wrap_positive(double psi) { return psi < 0 ? psi + kTwoPi : psi; }
// The pseudo-angle of p around the centre C = (0, radius) of a left turn,
// counter-clockwise from the start point o = (0, 0).
double turn_pseudo_angle(double radius, Vec2 p) { return pseudo_angle(radius - p.y, p.x); }

// The hot loops' AVX-512 clones (F with VL, DQ and BW, which the masks of
// the edge pass need: F alone keeps it scalar), taken where cpu_runs says.
#define AGV_AVX512 __attribute__((target("avx512f,avx512vl,avx512dq,avx512bw")))
bool cpu_has_avx512() {
  static const bool avx512 = cpu_runs(CpuIsa::avx512);  // inline here: asked at every pass
  return avx512;
}

// atan(t) for |t| <= 1 without a library call, so that a loop over many
// tentacles' keys vectorizes: |t| is moved next to the nearest of tan(j pi/8),
// j = 0, 1, 2 (atan a = c + atan((a - tan c) / (1 + a tan c))), which leaves
// |u| <= tan(pi/16), where twelve terms of the Taylor series are exact to
// double rounding (the first left out is below 2e-17 u).
[[gnu::always_inline]] inline double atan_unit(double t) {
  constexpr double kTaylor[12] = {1.0,       -1.0 / 3,  1.0 / 5,   -1.0 / 7,  1.0 / 9,   -1.0 / 11,
                                  1.0 / 13,  -1.0 / 15, 1.0 / 17,  -1.0 / 19, 1.0 / 21,  -1.0 / 23};
  const double a = std::abs(t);
  const bool far = a > 0.668178637919298919;  // tan(3 pi/16)
  const bool mid = a > 0.198912367379658006;  // tan(pi/16)
  const double tan_c = far ? 1.0 : (mid ? 0.414213562373095049 : 0.0);
  const double c = far ? M_PI / 4 : (mid ? M_PI / 8 : 0.0);
  const double u = (a - tan_c) / (1.0 + a * tan_c);
  const double z = u * u;
  double sum = kTaylor[11];
  for (int k = 10; k >= 0; --k) sum = sum * z + kTaylor[k];
  return std::copysign(c + u * sum, t);
}

// The inverse of pseudo_angle, as an angle in [0, 2pi]: in quadrant
// q = floor(p) the diamond's point is (1 - f, f) turned by q pi/2
// (f = p - q), at angle atan2(f, 1 - f) = pi/4 + atan(2f - 1), as f + (1 - f) = 1.
[[gnu::always_inline]] inline double angle_from_pseudo(double p) {
  const double q = std::floor(p);
  return q * (0.5 * M_PI) + 0.25 * M_PI + atan_unit(2.0 * (p - q) - 1.0);
}

// A zone's free length from its first contact's key (+inf: no contact): the
// key itself on a straight band, the arc length to its angle on an arc of
// `radius` (1 / |curvature|). A key past the band's end gives its length.
[[gnu::always_inline]] inline double length_from_key(bool straight, double radius, double length, double key) {
  if (straight) return std::min(key, length);
  const double arc = angle_from_pseudo(key) * radius;  // NaN for +inf, not used then
  return key <= std::numeric_limits<double>::max() ? std::min(length, arc) : length;
}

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

// The lesser pseudo-angle (around C = (0, radius)) of the crossings of the
// segment a + t d, t in [0, 1], with the circle of radius r about C, +inf for
// none: |f + t d| = r for f = a - C, t = (-B -+ sqrt(B^2 - A (|f|^2 - r^2))) / A
// with A = |d|^2, B = f.d, fa = |f|^2. Branch-free, as segment_arc_key.
[[gnu::always_inline]] inline double circle_crossing_key(double radius, Vec2 a, Vec2 d, double A, double B, double fa, double r) {
  const double none = std::numeric_limits<double>::infinity();
  const double disc = B * B - A * (fa - r * r);
  const bool real = (disc >= 0.0) & (A > 0.0) & (r > 0.0);
  const double root = std::sqrt(real ? disc : 0.0);
  const double t1 = (-B - root) / A, t2 = (-B + root) / A;
  const double k1 = real & (t1 >= 0.0) & (t1 <= 1.0) ? turn_pseudo_angle(radius, a + t1 * d) : none;
  const double k2 = real & (t2 >= 0.0) & (t2 <= 1.0) ? turn_pseudo_angle(radius, a + t2 * d) : none;
  return std::min(k1, k2);
}

// Whether segment s lies wholly inside the inner circle or wholly outside
// the outer one of the annulus [inner, outer] about C = (0, radius): then it
// misses the band and its rear cross-section (a cheap test before the exact
// one, for the many wall pieces of a turn that most tentacles never reach).
bool misses_annulus(double radius, double inner, double outer, const Segment& s) {
  const Vec2 center{0.0, radius};
  const double far2 = std::max(norm2(s.a - center), norm2(s.b - center));
  return far2 < inner * inner || distance_to_segment(center, s) > outer;
}

// The pseudo-angle of the first contact of a left-turning band (turn centre
// C = (0, radius), annulus [inner, outer]) with the segment from a to b, 0
// when it touches the band's rear cross-section (contact now), +inf for none.
// Branch-free (every candidate is worked out and masked, nothing returns
// early), so that a loop over many tentacles vectorizes (add_edge_contacts).
// (Ends as coordinates: a struct that a vectorized loop's body holds is
// kept in memory, which keeps the loop scalar.)
[[gnu::always_inline]] inline double segment_arc_key(double radius, double inner, double outer, double ax, double ay, double bx,
                                                     double by) {
  const double none = std::numeric_limits<double>::infinity();
  const Vec2 a{ax, ay}, b{bx, by}, d = b - a, f = a - Vec2{0.0, radius};
  // The rear cross-section is x = 0 for y in [R - outer, R - inner]: where the
  // segment crosses x = 0 (t_rear is inf or NaN when it runs parallel), or
  // the segment lies on that line.
  const double rear_lo = radius - outer, rear_hi = radius - inner;
  const double t_rear = -a.x / d.x, y_rear = a.y + t_rear * d.y;
  const bool crosses_rear = (t_rear >= 0.0) & (t_rear <= 1.0) & (y_rear >= rear_lo) & (y_rear <= rear_hi);
  const bool on_rear = (d.x == 0.0) & (a.x == 0.0) & (std::max(a.y, b.y) >= rear_lo) & (std::min(a.y, b.y) <= rear_hi);
  // Seen from C the polar angle is monotone along a line, so the first angle
  // of segment n annulus is at an end inside the annulus or a crossing of the
  // inner or outer circle. Candidates are compared by pseudo-angle.
  const double inner2 = inner * inner, outer2 = outer * outer, fa = norm2(f), fb = norm2(b - Vec2{0.0, radius});
  double best = (fa >= inner2) & (fa <= outer2) ? turn_pseudo_angle(radius, a) : none;
  best = std::min(best, (fb >= inner2) & (fb <= outer2) ? turn_pseudo_angle(radius, b) : none);
  const double A = norm2(d), B = dot(f, d);
  best = std::min(best, circle_crossing_key(radius, a, d, A, B, fa, inner));
  best = std::min(best, circle_crossing_key(radius, a, d, A, B, fa, outer));
  return crosses_rear | on_rear ? 0.0 : best;
}

// One zone's first contact as a key that orders contacts along the band: the
// x of the contact on a straight band, its pseudo-angle around C on an arc.
// Keys of points and segments are compared first; only the least becomes a
// length (one arc tangent per zone, not one per segment).
struct ZoneKeys {
  bool straight;
  ArcBand arc;
  const Band& band;
  Box bounds;  // holds the whole band (left-turn frame)

  ZoneKeys(double curvature, const Band& b)
      : straight(std::abs(curvature) < kStraight), arc(straight ? 1.0 : std::abs(curvature), b), band(b), bounds(band_bounds()) {}
  double of(const Segment& m) const {
    if (straight) return segment_straight(band, m);
    if (misses_annulus(arc.radius, arc.inner, arc.outer, m)) return std::numeric_limits<double>::infinity();
    return segment_arc_key(arc.radius, arc.inner, arc.outer, m.a.x, m.a.y, m.b.x, m.b.y);
  }
  double length(double key) const { return length_from_key(straight, arc.radius, band.length, key); }
  // False only when the segment's bounding box misses the band's: then it
  // cannot touch the band (a cheap test before the exact one).
  bool may_touch(const Segment& m) const {
    return std::max(m.a.x, m.b.x) >= bounds.x_min && std::min(m.a.x, m.b.x) <= bounds.x_max &&
           std::max(m.a.y, m.b.y) >= bounds.y_min && std::min(m.a.y, m.b.y) <= bounds.y_max;
  }

 private:
  // Without trigonometry: the arc's points (R sin psi, R (1 - cos psi)) for
  // psi in [0, phi] have x in [0, min(R, L)] while phi < pi/2, x >= 0 while
  // phi <= pi, |x| <= R, and y in [0, min(2R, L^2 / 2R)] (as
  // 1 - cos psi <= psi^2 / 2); the band lies within W/2 of its arc (a
  // millimetre more covers rounding). A straight band is its own box.
  Box band_bounds() const {
    const double grow = 0.5 * band.width + 1e-3;
    if (straight) return {-1e-3, band.length + 1e-3, -grow, grow};
    const double R = arc.radius, L = arc.phi_max * R, phi = arc.phi_max;
    const double x_lo = phi <= M_PI ? 0.0 : -R, x_hi = phi < 0.5 * M_PI ? std::min(R, L) : R;
    return {x_lo - grow, x_hi + grow, -grow, std::min(2.0 * R, L * L / (2.0 * R)) + grow};
  }
};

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
  const ZoneKeys zone(curvature, band);
  return zone.length(zone.of({mirror_if_right(curvature, edge.a), mirror_if_right(curvature, edge.b)}));
}

namespace {

// The keys of both zones' first contacts (D_s: zs, D_b: zb, built once per
// call of free_lengths) with a cloud of points, in one branch-free pass
// written so the compiler vectorizes it (omp simd min-reductions; NaN points
// fail every comparison and drop out as +inf).
struct PointKeys {
  float collision, warning;
};
[[gnu::always_inline]] inline PointKeys point_keys_body(double curvature, const ZoneKeys& zs, const ZoneKeys& zb,
                                                        std::span<const float> xs, std::span<const float> ys) {
  const std::size_t n = std::min(xs.size(), ys.size());
  const float* x = xs.data();
  const float* y = ys.data();
  const float inf = std::numeric_limits<float>::infinity();
  float best_s = inf, best_b = inf;

  if (zs.straight) {
    const float hs = static_cast<float>(0.5 * zs.band.width), ls = static_cast<float>(zs.band.length);
    const float hb = static_cast<float>(0.5 * zb.band.width), lb = static_cast<float>(zb.band.length);
#pragma omp simd reduction(min : best_s, best_b)
    for (std::size_t i = 0; i < n; ++i) {
      const float ay = std::fabs(y[i]);
      const bool ahead = (x[i] >= 0.0f) & (x[i] <= lb);
      const float in_s = ((ay <= hs) & ahead & (x[i] <= ls)) ? x[i] : inf;
      const float in_b = ((ay <= hb) & ahead) ? x[i] : inf;
      best_s = best_s < in_s ? best_s : in_s;
      best_b = best_b < in_b ? best_b : in_b;
    }
    return {best_s, best_b};
  }

  // Relative to the turn centre C = (0, R), rotated so that the start point o
  // has angle 0: (X, Y) = (R - y, x) for a left turn, y mirrored for a right.
  const ArcBand &arc_s = zs.arc, &arc_b = zb.arc;
  const float radius = static_cast<float>(arc_s.radius);
  const float sign = curvature < 0 ? -1.0f : 1.0f;
  const float a2s = static_cast<float>(arc_s.inner * arc_s.inner), b2s = static_cast<float>(arc_s.outer * arc_s.outer);
  const float a2b = static_cast<float>(arc_b.inner * arc_b.inner), b2b = static_cast<float>(arc_b.outer * arc_b.outer);
#pragma omp simd reduction(min : best_s, best_b)
  for (std::size_t i = 0; i < n; ++i) {
    const float px = radius - sign * y[i], py = x[i];
    const float d2 = px * px + py * py;
    const float r = px / (std::fabs(px) + std::fabs(py) + 1e-30f);  // +tiny: the point C itself
    const float pseudo = py >= 0.0f ? 1.0f - r : 3.0f + r;
    const float in_s = ((d2 >= a2s) & (d2 <= b2s)) ? pseudo : inf;
    const float in_b = ((d2 >= a2b) & (d2 <= b2b)) ? pseudo : inf;
    best_s = best_s < in_s ? best_s : in_s;
    best_b = best_b < in_b ? best_b : in_b;
  }
  return {best_s, best_b};
}

#if defined(__x86_64__)
AGV_AVX512 PointKeys point_keys_avx512(double curvature, const ZoneKeys& zs, const ZoneKeys& zb, std::span<const float> xs,
                                       std::span<const float> ys) {
  return point_keys_body(curvature, zs, zb, xs, ys);
}
#endif

// The same pass compiled for AVX-512 too, taken when the CPU has it.
PointKeys point_keys(double curvature, const ZoneKeys& zs, const ZoneKeys& zb, std::span<const float> xs, std::span<const float> ys) {
#if defined(__x86_64__)
  if (cpu_has_avx512()) return point_keys_avx512(curvature, zs, zb, xs, ys);
#endif
  return point_keys_body(curvature, zs, zb, xs, ys);
}

// The edges' part of the keys for a chunk of up to kLanes arc tentacles, one
// lane each, laid out for loops that vectorize over the lanes. A lane that
// holds no arc (a straight band, or past the chunk's end) has an empty box:
// no edge touches it here.
constexpr int kLanes = 16;
constexpr int kOneByOne = 4;  // an edge that at most this many lanes need is tested lane by lane
struct EdgeLanes {
  double sign[kLanes];  // -1: a right turn, mirrored in y
  double radius[kLanes], inner_s[kLanes], outer_s[kLanes], inner_b[kLanes], outer_b[kLanes];
  double x_min[kLanes], x_max[kLanes], y_min[kLanes], y_max[kLanes];  // D_b's bounds (left-turn frame)

  // Lanes 0.. of the tentacles curvatures[first], ... (at most kLanes).
  EdgeLanes(std::span<const double> curvatures, std::size_t first, const ZoneConfig& zones) {
    const double inf = std::numeric_limits<double>::infinity();
    for (int l = 0; l < kLanes; ++l) {
      const std::size_t t = first + static_cast<std::size_t>(l);
      const double curvature = t < curvatures.size() ? curvatures[t] : 0.0;
      const ZoneKeys s(curvature, zones.collision), b(curvature, zones.warning);
      const bool arc = t < curvatures.size() && !b.straight;
      sign[l] = curvature < 0 ? -1.0 : 1.0;
      radius[l] = b.arc.radius;
      inner_s[l] = s.arc.inner, outer_s[l] = s.arc.outer;
      inner_b[l] = b.arc.inner, outer_b[l] = b.arc.outer;
      x_min[l] = arc ? b.bounds.x_min : inf, x_max[l] = b.bounds.x_max;
      y_min[l] = b.bounds.y_min, y_max[l] = b.bounds.y_max;
    }
  }
  // False only when the box of the edge from (ax, ay) to (bx, by) (lane l's
  // left-turn frame) misses D_b's: then it touches neither zone.
  bool may_touch(int l, double ax, double ay, double bx, double by) const {
    return (std::max(ax, bx) >= x_min[l]) & (std::min(ax, bx) <= x_max[l]) & (std::max(ay, by) >= y_min[l]) &
           (std::min(ay, by) <= y_max[l]);
  }
};

// Each lane's keys during a pass.
struct LaneKeys {
  double key_s[kLanes], key_b[kLanes];
  // The edge under test may lower lane l's keys. (64-bit, as the doubles:
  // a narrower mask keeps the AVX-512 loops scalar.)
  std::int64_t need[kLanes];
};

[[gnu::always_inline]] inline void edge_pass_body(const EdgeLanes& L, LaneKeys& K, std::span<const Segment> edges) {
  for (const Segment& e : edges) {
    // First whether any lane needs the exact test: the edge's box meets D_b's
    // and the lesser pseudo-angle of its ends (which bounds the whole
    // segment's while it stays off the line x = 0: psi wraps only there, on
    // the ray from C through o) comes before both zones' first contact so
    // far. Most edges of a long path need none.
    const double ax = e.a.x, bx = e.b.x;
    const double off_start = (std::min(ax, bx) <= 0.0) & (std::max(ax, bx) >= 0.0) ? 0.0 : 1.0;
    // (The boxes alone first: no division, and most edges of a turn miss them all.)
    std::int64_t touched = 0;
#pragma omp simd reduction(+ : touched)
    for (int l = 0; l < kLanes; ++l) touched += L.may_touch(l, ax, L.sign[l] * e.a.y, bx, L.sign[l] * e.b.y) ? 1 : 0;
    if (touched == 0) continue;
    std::int64_t needed = 0;
#pragma omp simd reduction(+ : needed)
    for (int l = 0; l < kLanes; ++l) {
      const double ay = L.sign[l] * e.a.y, by = L.sign[l] * e.b.y;  // mirrored for a right turn
      const double bound = off_start * std::min(pseudo_angle(L.radius[l] - ay, ax), pseudo_angle(L.radius[l] - by, bx));
      K.need[l] = L.may_touch(l, ax, ay, bx, by) & (bound < std::max(K.key_s[l], K.key_b[l])) ? 1 : 0;
      needed += K.need[l];
    }
    // A few lanes one by one (D_s only where D_b's contact comes before D_s's
    // first so far: D_s lies inside D_b), many all at once.
    if (needed <= kOneByOne) {
      for (int l = 0; needed > 0 && l < kLanes; ++l) {
        if (!K.need[l]) continue;
        const double ay = L.sign[l] * e.a.y, by = L.sign[l] * e.b.y;
        if (misses_annulus(L.radius[l], L.inner_b[l], L.outer_b[l], {{ax, ay}, {bx, by}})) continue;
        const double key_b = segment_arc_key(L.radius[l], L.inner_b[l], L.outer_b[l], ax, ay, bx, by);
        K.key_b[l] = std::min(K.key_b[l], key_b);
        if (key_b < K.key_s[l])
          K.key_s[l] = std::min(K.key_s[l], segment_arc_key(L.radius[l], L.inner_s[l], L.outer_s[l], ax, ay, bx, by));
      }
      continue;
    }
#pragma omp simd
    for (int l = 0; l < kLanes; ++l) {
      const double ay = L.sign[l] * e.a.y, by = L.sign[l] * e.b.y;
      const double key_s = segment_arc_key(L.radius[l], L.inner_s[l], L.outer_s[l], ax, ay, bx, by);
      const double key_b = segment_arc_key(L.radius[l], L.inner_b[l], L.outer_b[l], ax, ay, bx, by);
      K.key_s[l] = K.need[l] ? std::min(K.key_s[l], key_s) : K.key_s[l];
      K.key_b[l] = K.need[l] ? std::min(K.key_b[l], key_b) : K.key_b[l];
    }
  }
}

#if defined(__x86_64__)
AGV_AVX512 void edge_pass_avx512(const EdgeLanes& lanes, LaneKeys& keys, std::span<const Segment> edges) {
  edge_pass_body(lanes, keys, edges);
}
#endif

void edge_pass(const EdgeLanes& lanes, LaneKeys& keys, std::span<const Segment> edges) {
#if defined(__x86_64__)
  if (cpu_has_avx512()) return edge_pass_avx512(lanes, keys, edges);
#endif
  edge_pass_body(lanes, keys, edges);
}

// A straight band's edge contacts, edge by edge: a contact's key is its x, so
// an edge whose nearer end lies beyond both first contacts so far changes
// neither (the max: a miss keys as the band's length, so D_s's key can be
// short of D_b's), and D_s, inside D_b, is touched no earlier than D_b.
void add_straight_edge_contacts(const ZoneKeys& s, const ZoneKeys& b, std::span<const Segment> edges, ZoneContactKeys& key) {
  for (const Segment& e : edges) {
    if (!b.may_touch(e) || std::min(e.a.x, e.b.x) >= std::max(key.collision, key.warning)) continue;
    const double warning = b.of(e);
    key.warning = std::min(key.warning, warning);
    if (warning < key.collision) key.collision = std::min(key.collision, s.of(e));
  }
}

}  // namespace

namespace {

// One chunk's edge pass: keys[first + l] through lane l of `lanes`, the
// straight bands' by add_straight(t, keys[t]), edge by edge.
template <class AddStraight>
void add_chunk_edge_contacts(const EdgeLanes& lanes, std::span<const double> curvatures, std::size_t first,
                             std::span<const Segment> edges, std::span<ZoneContactKeys> keys, AddStraight add_straight) {
  const std::size_t end = std::min(first + kLanes, std::min(curvatures.size(), keys.size()));
  const double inf = std::numeric_limits<double>::infinity();
  LaneKeys lane_keys;
  for (int l = 0; l < kLanes; ++l) {
    const std::size_t t = first + static_cast<std::size_t>(l);
    lane_keys.key_s[l] = t < end ? keys[t].collision : inf;
    lane_keys.key_b[l] = t < end ? keys[t].warning : inf;
  }
  edge_pass(lanes, lane_keys, edges);
  for (std::size_t t = first; t < end; ++t) {
    const std::size_t l = t - first;
    if (std::abs(curvatures[t]) >= kStraight) keys[t] = {lane_keys.key_s[l], lane_keys.key_b[l]};
    else add_straight(t, keys[t]);
  }
}

// The points' part of a tentacle's keys.
ZoneContactKeys point_contact_keys(double curvature, const ZoneKeys& s, const ZoneKeys& b, std::span<const float> xs,
                                   std::span<const float> ys, std::span<const PointRun> runs) {
  double key_s = std::numeric_limits<double>::infinity(), key_b = key_s;
  for (const PointRun& run : runs) {
    const std::size_t n = run.end - run.first;
    const PointKeys points = point_keys(curvature, s, b, xs.subspan(run.first, n), ys.subspan(run.first, n));
    key_s = std::min(key_s, static_cast<double>(points.collision));
    key_b = std::min(key_b, static_cast<double>(points.warning));
  }
  return {key_s, key_b};
}

}  // namespace

void add_edge_contacts(std::span<const double> curvatures, const ZoneConfig& zones, std::span<const Segment> edges,
                       std::span<ZoneContactKeys> keys) {
  if (edges.empty()) return;
  const ZoneKeys s(0.0, zones.collision), b(0.0, zones.warning);  // every straight band's
  const auto add_straight = [&](std::size_t, ZoneContactKeys& key) { add_straight_edge_contacts(s, b, edges, key); };
  for (std::size_t first = 0; first < std::min(curvatures.size(), keys.size()); first += kLanes)
    add_chunk_edge_contacts(EdgeLanes(curvatures, first, zones), curvatures, first, edges, keys, add_straight);
}

ZoneContactKeys zone_contact_keys(double curvature, const ZoneConfig& zones, std::span<const float> xs, std::span<const float> ys,
                                  std::span<const PointRun> runs, std::span<const Segment> edges) {
  ZoneContactKeys keys = point_contact_keys(curvature, ZoneKeys(curvature, zones.collision), ZoneKeys(curvature, zones.warning), xs, ys, runs);
  add_edge_contacts(std::span(&curvature, 1), zones, edges, std::span(&keys, 1));
  return keys;
}

// The family's constants, worked out once. (ZoneKeys refer to the Bands of
// `zones`: an Impl is made on the heap and never moves.)
struct TentacleZones::Impl {
  ZoneConfig zones;
  std::vector<double> curvatures;
  std::vector<ZoneKeys> collision, warning;  // per tentacle
  std::vector<EdgeLanes> chunks;             // per kLanes tentacles

  Impl(std::span<const double> c, const ZoneConfig& z) : zones(z), curvatures(c.begin(), c.end()) {
    collision.reserve(c.size());
    warning.reserve(c.size());
    for (const double k : curvatures) collision.emplace_back(k, zones.collision), warning.emplace_back(k, zones.warning);
    for (std::size_t first = 0; first < c.size(); first += kLanes) chunks.emplace_back(curvatures, first, zones);
  }
};

TentacleZones::TentacleZones(std::span<const double> curvatures, const ZoneConfig& zones)
    : impl_(std::make_shared<const Impl>(curvatures, zones)) {}

std::size_t TentacleZones::size() const { return impl_->curvatures.size(); }
std::span<const double> TentacleZones::curvatures() const { return impl_->curvatures; }

ZoneContactKeys TentacleZones::point_keys(std::size_t t, std::span<const float> xs, std::span<const float> ys,
                                          std::span<const PointRun> runs) const {
  const Impl& z = *impl_;
  return point_contact_keys(z.curvatures[t], z.collision[t], z.warning[t], xs, ys, runs);
}

void TentacleZones::add_edge_contacts(std::span<const Segment> edges, std::span<ZoneContactKeys> keys) const {
  const Impl& z = *impl_;
  if (edges.empty()) return;
  const auto add_straight = [&](std::size_t t, ZoneContactKeys& key) {
    add_straight_edge_contacts(z.collision[t], z.warning[t], edges, key);
  };
  for (std::size_t c = 0; c < z.chunks.size(); ++c) add_chunk_edge_contacts(z.chunks[c], z.curvatures, c * kLanes, edges, keys, add_straight);
}

void free_lengths_from_keys(std::span<const double> curvatures, const ZoneConfig& zones, std::span<const ZoneContactKeys> keys,
                            std::span<ZoneFreeLengths> lengths) {
  const std::size_t n = std::min({curvatures.size(), keys.size(), lengths.size()});
  const double length_s = zones.collision.length, length_b = zones.warning.length;
  const double* curvature = curvatures.data();
  const ZoneContactKeys* key = keys.data();
  ZoneFreeLengths* out = lengths.data();
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const double c = std::abs(curvature[i]);
    const bool straight = c < kStraight;
    const double radius = 1.0 / (straight ? 1.0 : c);  // as ArcBand's
    out[i].collision = length_from_key(straight, radius, length_s, key[i].collision);
    out[i].warning = length_from_key(straight, radius, length_b, key[i].warning);
  }
}

ZoneFreeLengths free_lengths(double curvature, const ZoneConfig& zones, std::span<const float> xs, std::span<const float> ys,
                             std::span<const PointRun> runs, std::span<const Segment> edges) {
  const ZoneContactKeys keys = zone_contact_keys(curvature, zones, xs, ys, runs, edges);
  ZoneFreeLengths lengths;
  free_lengths_from_keys(std::span(&curvature, 1), zones, std::span(&keys, 1), std::span(&lengths, 1));
  return lengths;
}

ZoneFreeLengths free_lengths(double curvature, const ZoneConfig& zones, std::span<const float> xs, std::span<const float> ys,
                             std::span<const Segment> edges) {
  const PointRun all{0, std::min(xs.size(), ys.size())};
  return free_lengths(curvature, zones, xs, ys, std::span(&all, 1), edges);
}

namespace {

// The rectangle's farthest point along the ray (slab clipping), -inf: missed.
double farthest_in_box(const Box& box, Vec2 o, Vec2 u) {
  double enter = 0.0, leave = std::numeric_limits<double>::infinity();
  const double lo[2] = {box.x_min, box.y_min}, hi[2] = {box.x_max, box.y_max}, from[2] = {o.x, o.y}, along[2] = {u.x, u.y};
  for (int a = 0; a < 2; ++a) {
    if (along[a] == 0.0) {
      if (from[a] < lo[a] || from[a] > hi[a]) return -std::numeric_limits<double>::infinity();
      continue;
    }
    const double t0 = (lo[a] - from[a]) / along[a], t1 = (hi[a] - from[a]) / along[a];
    enter = std::max(enter, std::min(t0, t1));
    leave = std::min(leave, std::max(t0, t1));
  }
  return enter <= leave ? leave : -std::numeric_limits<double>::infinity();
}

}  // namespace

double farthest_along_ray(double curvature, const Band& band, Vec2 origin, Vec2 direction) {
  const Vec2 o = mirror_if_right(curvature, origin), u = mirror_if_right(curvature, direction);
  if (std::abs(curvature) < kStraight) return farthest_in_box({0.0, band.length, -0.5 * band.width, 0.5 * band.width}, o, u);
  // Along the ray the band's points form intervals whose ends are where the
  // ray crosses the band's boundary: its inner or outer circle, or the
  // radial lines of its start (psi = 0) and end (psi = phi_max). The farthest
  // crossing that lies on the band (to rounding) is the answer.
  const ArcBand arc(std::abs(curvature), band);
  constexpr double kTolerance = 1e-9;
  double best = -std::numeric_limits<double>::infinity();
  auto consider = [&](double t) {
    if (!(t >= 0.0) || t <= best) return;
    const Vec2 q = o + t * u;
    const double rho = norm(q - arc.center);
    if (rho < arc.inner - kTolerance || rho > arc.outer + kTolerance) return;
    const double psi = wrap_positive(arc.angle_of(q));
    if (arc.phi_max < kTwoPi && psi > arc.phi_max + kTolerance && psi < kTwoPi - kTolerance) return;
    best = t;
  };
  consider(0.0);
  const Vec2 w = o - arc.center;
  const double half_b = dot(w, u), c = norm2(w);
  for (double rho : {arc.inner, arc.outer}) {
    const double disc = half_b * half_b - (c - rho * rho);
    if (disc < 0.0) continue;
    consider(-half_b - std::sqrt(disc));
    consider(-half_b + std::sqrt(disc));
  }
  for (double psi : {0.0, arc.phi_max}) {
    const Vec2 e{std::sin(psi), -std::cos(psi)};  // from C towards the band's cross-section at psi
    const double denom = cross(u, e);
    if (denom != 0.0) consider(cross(arc.center - o, e) / denom);
  }
  return best;
}

}  // namespace agv
