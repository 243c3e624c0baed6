#include "agv/global_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace agv {
namespace {

void simplify_range(std::span<const Vec2> pts, std::size_t first, std::size_t last, double tol,
                    std::vector<bool>& keep) {
  double worst = -1.0;
  std::size_t worst_i = first;
  for (std::size_t i = first + 1; i < last; ++i) {
    const double d = distance_to_segment(pts[i], Segment{pts[first], pts[last]});
    if (d > worst) worst = d, worst_i = i;
  }
  if (worst > tol) {
    keep[worst_i] = true;
    simplify_range(pts, first, worst_i, tol, keep);
    simplify_range(pts, worst_i, last, tol, keep);
  }
}

// Offset of a polyline by `offset` along the left normal, using the mitre at
// interior vertices so that straight runs stay exactly parallel.
std::vector<Vec2> offset_polyline(std::span<const Vec2> pts, double offset) {
  std::vector<Vec2> out(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 t_in = i > 0 ? pts[i] - pts[i - 1] : pts[1] - pts[0];
    const Vec2 t_out = i + 1 < pts.size() ? pts[i + 1] - pts[i] : t_in;
    const Vec2 n_in = (1.0 / norm(t_in)) * left_normal(t_in);
    const Vec2 n_out = (1.0 / norm(t_out)) * left_normal(t_out);
    Vec2 m = n_in + n_out;
    const double cos_half = 0.5 * norm(m);
    m = (1.0 / norm(m)) * m;
    out[i] = pts[i] + (offset / std::max(cos_half, 0.2)) * m;
  }
  return out;
}

}  // namespace

std::vector<Vec2> simplify_polyline(std::span<const Vec2> points, double tolerance) {
  if (points.size() < 3) return {points.begin(), points.end()};
  std::vector<bool> keep(points.size(), false);
  keep.front() = keep.back() = true;
  simplify_range(points, 0, points.size() - 1, tolerance, keep);
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (keep[i]) out.push_back(points[i]);
  return out;
}

Result<GlobalPath> GlobalPath::create(std::span<const Vec2> points, double aisle_width, double tolerance) {
  if (!(aisle_width > 0.0) || !std::isfinite(aisle_width))
    return Status{StatusCode::invalid_argument, "aisle width must be positive and finite"};
  std::vector<Vec2> distinct;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2 p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return Status{StatusCode::invalid_argument, "path point " + std::to_string(i) + " is not finite"};
    if (distinct.empty() || norm(p - distinct.back()) > 1e-9) distinct.push_back(p);
  }
  if (distinct.size() < 2)
    return Status{StatusCode::invalid_argument, "a path needs at least two distinct points"};

  GlobalPath path;
  path.aisle_width_ = aisle_width;
  path.points_ = simplify_polyline(distinct, tolerance);
  path.s_.resize(path.points_.size());
  path.s_[0] = 0.0;
  for (std::size_t i = 1; i < path.points_.size(); ++i)
    path.s_[i] = path.s_[i - 1] + norm(path.points_[i] - path.points_[i - 1]);

  // Walls from the dense centreline (offsets of a simplified line would cut
  // corners on the inside of a turn), then simplified themselves.
  for (double side : {+0.5, -0.5}) {
    const auto wall = simplify_polyline(offset_polyline(distinct, side * aisle_width), tolerance);
    for (std::size_t i = 1; i < wall.size(); ++i) path.edges_.push_back({wall[i - 1], wall[i]});
  }
  std::vector<Segment> centreline;
  for (std::size_t i = 1; i < path.points_.size(); ++i) centreline.push_back({path.points_[i - 1], path.points_[i]});
  path.centreline_grid_ = SegmentGrid(centreline, kGridCell);
  path.edge_grid_ = SegmentGrid(path.edges_, kGridCell);
  return path;
}

// The foot of `p` on centreline segment i, and its squared distance.
GlobalPath::Foot GlobalPath::foot_on(std::size_t i, Vec2 p) const {
  const std::size_t last = points_.size() - 2;
  const Vec2 a = points_[i], d = points_[i + 1] - a;
  const double len = s_[i + 1] - s_[i];
  double t = dot(p - a, d) / (len * len);
  // Past either end the path continues straight along its end tangent.
  const double lo = i == 0 ? -std::numeric_limits<double>::infinity() : 0.0;
  const double hi = i == last ? std::numeric_limits<double>::infinity() : 1.0;
  t = std::clamp(t, lo, hi);
  Foot f;
  f.projection.point = a + t * d;
  f.projection.tangent = (1.0 / len) * d;
  f.projection.s = s_[i] + t * len;
  f.projection.lateral = cross(f.projection.tangent, p - f.projection.point);
  f.d2 = norm2(p - f.projection.point);
  return f;
}

PathProjection GlobalPath::project(Vec2 p) const {
  // The nearest segment, ties to the lowest index. The two end segments
  // always count (they extend to infinity); the rest come from the grid,
  // ring by ring, until no unvisited cell can hold a nearer one, so the
  // cost follows the segments near `p`, not the route's length.
  Foot best;
  std::size_t best_i = 0;
  const auto consider = [&](std::size_t i) {
    const Foot f = foot_on(i, p);
    if (f.d2 < best.d2 || (f.d2 == best.d2 && i < best_i)) best = f, best_i = i;
  };
  consider(0);
  consider(points_.size() - 2);
  constexpr int kMaxRings = 8;
  for (int k = 0; k <= kMaxRings; ++k) {
    centreline_grid_.for_each_in_ring(p, k, consider);
    const double bound = k * centreline_grid_.cell();
    if (best.d2 < bound * bound) return best.projection;
  }
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) consider(i);  // far from the path: every segment
  return best.projection;
}

void GlobalPath::edges_near(Vec2 p, double radius, std::vector<std::uint32_t>& out) const { edge_grid_.near(p, radius, out); }

std::size_t GlobalPath::segment_at(double s) const {
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const std::size_t i = it == s_.begin() ? 0 : static_cast<std::size_t>(it - s_.begin()) - 1;
  return std::min(i, points_.size() - 2);
}

Vec2 GlobalPath::point_at(double s) const {
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segment_at(s);
  const double t = (s - s_[i]) / (s_[i + 1] - s_[i]);
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

Vec2 GlobalPath::tangent_at(double s) const {
  const std::size_t i = segment_at(std::clamp(s, 0.0, length()));
  const Vec2 d = points_[i + 1] - points_[i];
  return (1.0 / norm(d)) * d;
}

}  // namespace agv
