#pragma once
// The global path the AGV follows, with the aisle around it: an arc-length
// parameterized polyline (tangent, left normal, signed lateral offset) and
// the aisle edges D_edge as wall segments at +-aisle_width/2.
//
// Built once when the vehicle receives a path (this allocates); queries are
// allocation-free and safe to call from the control loop.
#include <limits>
#include <span>
#include <vector>

#include "agv/geometry.hpp"
#include "agv/segment_grid.hpp"
#include "agv/status.hpp"

namespace agv {

struct PathProjection {
  double s = 0.0;        // arc length of the foot point (extrapolated past the ends)
  double lateral = 0.0;  // signed offset of the query point, left of the path positive
  Vec2 point;            // foot point on the path
  Vec2 tangent;          // unit tangent at the foot point
};

class GlobalPath {
 public:
  // `points`: the path centreline (>= 2 distinct finite points, e.g. the
  // smoothed path from the trainer's path tools). The centreline and the walls
  // are simplified to within `tolerance` metres (Douglas-Peucker), so a
  // straight aisle costs one segment per wall and a turn a few dozen.
  static Result<GlobalPath> create(std::span<const Vec2> points, double aisle_width,
                                   double tolerance = 5e-3);

  double length() const { return s_.back(); }
  double aisle_width() const { return aisle_width_; }
  std::span<const Vec2> points() const { return points_; }
  std::span<const Segment> edges() const { return edges_; }

  // The nearest point of the centreline (ties: the earlier segment). Costs
  // what the path holds near `p` (segment_grid.hpp), not its length.
  PathProjection project(Vec2 p) const;
  // Indices into edges() of the walls within `radius` of `p` (and maybe a few
  // a little further), each once, ascending, appended to `out`; allocation-free
  // when `out` has room for edges().size().
  void edges_near(Vec2 p, double radius, std::vector<std::uint32_t>& out) const;
  // Point and unit tangent at arc length s, clamped to [0, length()].
  Vec2 point_at(double s) const;
  Vec2 tangent_at(double s) const;

 private:
  GlobalPath() = default;
  std::size_t segment_at(double s) const;
  struct Foot {
    PathProjection projection;
    double d2 = std::numeric_limits<double>::infinity();
  };
  Foot foot_on(std::size_t i, Vec2 p) const;
  static constexpr double kGridCell = 2.0;  // [m]: a zone's reach spans a few cells

  std::vector<Vec2> points_;
  std::vector<double> s_;  // cumulative arc length per point
  std::vector<Segment> edges_;
  double aisle_width_ = 0.0;
  SegmentGrid centreline_grid_, edge_grid_;
};

// Douglas-Peucker: the subset of `points` within `tolerance` of the original.
std::vector<Vec2> simplify_polyline(std::span<const Vec2> points, double tolerance);

}  // namespace agv
