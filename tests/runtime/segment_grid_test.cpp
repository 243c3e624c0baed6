// The path's segment grid answers exactly what a scan of every segment
// answers: projections equal the brute-force nearest point (ties to the
// earlier segment), and edges_near misses no wall within the radius.
#include "agv/segment_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "agv/global_path.hpp"

namespace agv {
namespace {

// The projection as GlobalPath did it before the grid: every segment.
PathProjection brute_force_project(const GlobalPath& path, Vec2 p) {
  const auto pts = path.points();
  std::vector<double> s(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) s[i] = s[i - 1] + norm(pts[i] - pts[i - 1]);
  PathProjection best;
  double best_d2 = std::numeric_limits<double>::infinity();
  const std::size_t last = pts.size() - 2;
  for (std::size_t i = 0; i <= last; ++i) {
    const Vec2 a = pts[i], d = pts[i + 1] - a;
    const double len = s[i + 1] - s[i];
    const double lo = i == 0 ? -std::numeric_limits<double>::infinity() : 0.0;
    const double hi = i == last ? std::numeric_limits<double>::infinity() : 1.0;
    const double t = std::clamp(dot(p - a, d) / (len * len), lo, hi);
    const Vec2 foot = a + t * d;
    if (norm2(p - foot) < best_d2) {
      best_d2 = norm2(p - foot);
      best.point = foot;
      best.tangent = (1.0 / len) * d;
      best.s = s[i] + t * len;
      best.lateral = cross(best.tangent, p - foot);
    }
  }
  return best;
}

// A winding route: arcs left and right of random radius, `length` metres long.
std::vector<Vec2> winding_route(double length, std::mt19937& rng) {
  std::uniform_real_distribution<double> radius(3.0, 15.0), turn(-1.5, 1.5);
  std::vector<Vec2> pts{{0, 0}};
  double heading = 0.0, s = 0.0;
  while (s < length) {
    const double r = radius(rng), sweep = turn(rng);
    const int n = std::max(2, static_cast<int>(std::abs(sweep) * r / 0.1));
    for (int k = 0; k < n; ++k) {
      heading += sweep / n;
      const double step = std::abs(sweep) * r / n;
      pts.push_back(pts.back() + Vec2{step * std::cos(heading), step * std::sin(heading)});
      s += step;
    }
  }
  return pts;
}

TEST(SegmentGrid, ProjectionEqualsTheScanOfEverySegment) {
  std::mt19937 rng(5);
  for (const double length : {20.0, 300.0}) {
    auto path = GlobalPath::create(winding_route(length, rng), 2.0);
    ASSERT_TRUE(path.ok());
    std::uniform_int_distribution<std::size_t> pick(0, path->points().size() - 1);
    std::uniform_real_distribution<double> off(-30.0, 30.0), near(-1.5, 1.5);
    for (int q = 0; q < 4000; ++q) {
      const Vec2 base = path->points()[pick(rng)];
      const Vec2 p = q % 4 == 0 ? base + Vec2{off(rng), off(rng)} : base + Vec2{near(rng), near(rng)};  // far ones too
      const PathProjection a = path->project(p), b = brute_force_project(*path, p);
      ASSERT_DOUBLE_EQ(a.s, b.s) << "query " << q << " at " << p.x << "," << p.y;
      ASSERT_DOUBLE_EQ(a.lateral, b.lateral);
      ASSERT_DOUBLE_EQ(a.tangent.x, b.tangent.x);
    }
    // Before the start and past the end the path extends along its end tangents.
    const Vec2 before = path->points().front() - 40.0 * path->tangent_at(0.0);
    EXPECT_NEAR(path->project(before).s, -40.0, 1e-9);
  }
}

TEST(SegmentGrid, EdgesNearMissNoWallWithinTheRadius) {
  std::mt19937 rng(9);
  auto path = GlobalPath::create(winding_route(200.0, rng), 2.0);
  ASSERT_TRUE(path.ok());
  std::uniform_int_distribution<std::size_t> pick(0, path->points().size() - 1);
  std::uniform_real_distribution<double> off(-4.0, 4.0);
  std::vector<std::uint32_t> ids;
  ids.reserve(path->edges().size());
  for (int q = 0; q < 2000; ++q) {
    const Vec2 p = path->points()[pick(rng)] + Vec2{off(rng), off(rng)};
    ids.clear();
    path->edges_near(p, 3.0, ids);
    ASSERT_TRUE(std::is_sorted(ids.begin(), ids.end()));
    ASSERT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end()) << "each once";
    for (std::uint32_t i = 0; i < path->edges().size(); ++i) {
      if (distance_to_segment(p, path->edges()[i]) <= 3.0) {
        ASSERT_TRUE(std::binary_search(ids.begin(), ids.end(), i)) << "wall " << i << " is within 3 m of query " << q;
      }
    }
    ASSERT_LT(ids.size(), path->edges().size() / 4) << "a few near ones, not the whole route";
  }
}

TEST(SegmentGrid, ALongDiagonalSegmentIsFoundAlongItsLength) {
  const Segment s{{-500, -500}, {700, 650}};
  const SegmentGrid grid(std::span<const Segment>(&s, 1), 2.0);
  std::vector<std::uint32_t> out;
  for (double t = 0.0; t <= 1.0; t += 0.0137) {
    out.clear();
    grid.near(s.a + t * (s.b - s.a) + Vec2{0.3, -0.2}, 0.5, out);
    ASSERT_EQ(out.size(), 1u) << t;
  }
  // The one segment comes up in every cell of a wide query: it is listed
  // once, and the duplicates never needed more room than one.
  std::vector<std::uint32_t> tight;
  tight.reserve(1);
  grid.near(s.a + 0.5 * (s.b - s.a), 8.0, tight);
  EXPECT_EQ(tight.size(), 1u);
  EXPECT_EQ(tight.capacity(), 1u);
  out.clear();
  grid.near({600, -400}, 3.0, out);
  EXPECT_TRUE(out.empty()) << "far from the segment";
  out.clear();
  grid.near({1e300, -1e300}, 3.0, out);  // a wild query point is no crash
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace agv
