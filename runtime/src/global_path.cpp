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
  return path;
}

PathProjection GlobalPath::project(Vec2 p) const {
  PathProjection best;
  double best_d2 = std::numeric_limits<double>::infinity();
  const std::size_t last = points_.size() - 2;
  for (std::size_t i = 0; i <= last; ++i) {
    const Vec2 a = points_[i], d = points_[i + 1] - a;
    const double len = s_[i + 1] - s_[i];
    double t = dot(p - a, d) / (len * len);
    // Past either end the path continues straight along its end tangent.
    const double lo = i == 0 ? -std::numeric_limits<double>::infinity() : 0.0;
    const double hi = i == last ? std::numeric_limits<double>::infinity() : 1.0;
    t = std::clamp(t, lo, hi);
    const Vec2 foot = a + t * d;
    const double d2 = norm2(p - foot);
    if (d2 < best_d2) {
      best_d2 = d2;
      best.point = foot;
      best.tangent = (1.0 / len) * d;
      best.s = s_[i] + t * len;
      best.lateral = cross(best.tangent, p - foot);
    }
  }
  return best;
}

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
