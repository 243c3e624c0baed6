#include "agv/zones.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "agv/tentacles.hpp"
#include "agv/zone_class.hpp"

namespace agv {
namespace {

// Reference by brute force: the band swept over [0, s] is the union of its
// cross-sections, so the free length is the first s (on a fine grid) whose
// cross-section touches the shape.
Segment cross_section(double curvature, const Band& band, double s) {
  double x, y, heading = curvature * s;
  if (std::abs(curvature) < 1e-12) x = s, y = 0;
  else x = std::sin(heading) / curvature, y = (1 - std::cos(heading)) / curvature;
  const Vec2 n{-std::sin(heading), std::cos(heading)};
  const Vec2 c{x, y};
  return {c + (0.5 * band.width) * n, c - (0.5 * band.width) * n};
}

bool segments_touch(const Segment& p, const Segment& q) {
  auto orient = [](Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); };
  const double d1 = orient(q.a, q.b, p.a), d2 = orient(q.a, q.b, p.b);
  const double d3 = orient(p.a, p.b, q.a), d4 = orient(p.a, p.b, q.b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

template <typename Touches>
double brute_force(double curvature, const Band& band, Touches touches, double ds = 2e-4) {
  for (double s = 0; s <= band.length; s += ds)
    if (touches(cross_section(curvature, band, s))) return s;
  return band.length;
}

const Band kBand{0.5, 1.5};

TEST(ZonesStraight, CircleAheadIsHitAtItsNearSide) {
  EXPECT_NEAR(free_length(0.0, kBand, Circle{{1.0, 0.0}, 0.2}), 0.8, 1e-12);
}

TEST(ZonesStraight, CircleBesideIsHitAtTheBandCorner) {
  // |c_y| - W/2 = 0.15: the disk meets the band's side at x = 1 - sqrt(0.2^2 - 0.15^2).
  EXPECT_NEAR(free_length(0.0, kBand, Circle{{1.0, 0.4}, 0.2}), 1.0 - std::sqrt(0.04 - 0.0225), 1e-12);
  EXPECT_EQ(free_length(0.0, kBand, Circle{{1.0, 0.46}, 0.2}), kBand.length);  // 1 cm clear of the band
}

TEST(ZonesStraight, CircleBehindOrFarIsClearAndOverlapIsZero) {
  EXPECT_EQ(free_length(0.0, kBand, Circle{{-1.0, 0.0}, 0.2}), kBand.length);
  EXPECT_EQ(free_length(0.0, kBand, Circle{{2.0, 0.0}, 0.2}), kBand.length);
  EXPECT_EQ(free_length(0.0, kBand, Circle{{0.1, 0.0}, 0.2}), 0.0);
}

TEST(ZonesArc, PointOnTheArcIsReachedAfterAQuarterTurn) {
  // R = 1, centre (0, 1): body point (1, 1) lies a quarter turn along.
  const float xs[] = {1.0f}, ys[] = {1.0f};
  const ZoneConfig z{{0.5, 3.0}, {0.8, 3.0}};
  const ZoneFreeLengths f = free_lengths(1.0, z, xs, ys);
  EXPECT_NEAR(f.collision, M_PI / 2, 1e-5);
  EXPECT_NEAR(f.warning, M_PI / 2, 1e-5);
  const float ys_right[] = {-1.0f};
  EXPECT_NEAR(free_lengths(-1.0, z, xs, ys_right).collision, M_PI / 2, 1e-5);  // the mirror image
}

TEST(ZonesArc, CircleOnTheArcIsHitAtItsTangent) {
  // Disk of r = 0.1 on the centreline a quarter turn along: tangent points
  // inside the annulus, so contact at (pi/2 - asin(0.1)) R.
  const Band band{0.5, 3.0};
  EXPECT_NEAR(free_length(1.0, band, Circle{{1.0, 1.0}, 0.1}), M_PI / 2 - std::asin(0.1), 1e-12);
  EXPECT_NEAR(free_length(-1.0, band, Circle{{1.0, -1.0}, 0.1}), M_PI / 2 - std::asin(0.1), 1e-12);
}

TEST(ZonesArc, CircleInsideTheTurnIsBoundedByTheInnerEdge) {
  // rho_c = 0.5 from C, r = 0.4: tangent radius 0.3 < inner radius 0.75, so the
  // first contact is where the disk crosses the inner circle (law of cosines).
  const Band band{0.5, 3.0};
  const double delta = std::acos((0.75 * 0.75 + 0.25 - 0.16) / (2 * 0.75 * 0.5));
  EXPECT_NEAR(free_length(1.0, band, Circle{{0.5, 1.0}, 0.4}), M_PI / 2 - delta, 1e-12);
  EXPECT_EQ(free_length(1.0, band, Circle{{0.0, 1.0}, 0.2}), band.length);  // in the hole
}

TEST(ZonesArc, SegmentCrossingTheStartIsHitAtZero) {
  EXPECT_EQ(free_length(1.0, kBand, Segment{{0.0, -1.0}, {0.0, 1.0}}), 0.0);
  EXPECT_EQ(free_length(0.0, kBand, Segment{{0.0, -1.0}, {0.0, 1.0}}), 0.0);
}

// A wall along a radius of the turn at angle psi from the start is first
// touched after the arc length R psi: across the whole turn (every octant of
// the arc tangent the key becomes), both ways, tight and wide turns.
TEST(ZonesArc, RadialWallIsReachedAtItsAngleAllTheWayRound) {
  for (const double kappa : {2.0, 0.9, 0.25}) {
    const double R = 1.0 / kappa;
    const Band band{0.5, 2.0 * M_PI * R + 1.0};
    for (int i = 1; i < 720; ++i) {
      const double psi = i * (2.0 * M_PI / 720) - 1e-3;  // off the octants' ends too
      const Vec2 out{std::sin(psi), -std::cos(psi)};  // from C = (0, R) towards the arc at psi
      const Segment wall{Vec2{0.0, R} + (R - 0.4) * out, Vec2{0.0, R} + (R + 0.4) * out};
      ASSERT_NEAR(free_length(kappa, band, wall), R * psi, 1e-12 * R) << "kappa " << kappa << " psi " << psi;
      const Segment mirrored{{wall.a.x, -wall.a.y}, {wall.b.x, -wall.b.y}};
      ASSERT_NEAR(free_length(-kappa, band, mirrored), R * psi, 1e-12 * R) << "kappa " << -kappa << " psi " << psi;
    }
  }
}

// Both zones' keys equal, tentacle by tentacle.
void expect_same_keys(const std::vector<ZoneContactKeys>& got, const std::vector<ZoneContactKeys>& want, const std::vector<double>& kappas) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].collision, want[i].collision) << "kappa " << kappas[i];
    EXPECT_EQ(got[i].warning, want[i].warning) << "kappa " << kappas[i];
  }
}

// Many tentacles' keys turned into lengths at once give what each tentacle's
// free_lengths gives alone, contact or none, straight or turning.
TEST(ZonesProperty, LengthsFromKeysInOnePassEqualEachTentacleAlone) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<float> ux(0.0f, 3.0f), uy(-3.0f, -0.4f);  // returns on the right only
  std::vector<float> xs(40), ys(40);
  for (std::size_t i = 0; i < xs.size(); ++i) xs[i] = ux(gen), ys[i] = uy(gen);
  const std::vector<Segment> edges{{{-1.0, -1.0}, {6.0, -1.3}}};
  const ZoneConfig z;
  const TentacleFamily family{0.5, 1.6, 15};
  std::vector<double> kappas{0.0, 1e-12, -4.0};
  for (int k = 0; k < family.n; ++k) kappas.push_back(family.curvature(k));
  const PointRun all{0, xs.size()};
  std::vector<ZoneContactKeys> keys;
  for (double kappa : kappas) keys.push_back(zone_contact_keys(kappa, z, xs, ys, std::span(&all, 1), edges));
  const TentacleZones family_zones(kappas, z);  // the same, the family's constants worked out once
  std::vector<ZoneContactKeys> family_keys;
  for (std::size_t i = 0; i < kappas.size(); ++i) family_keys.push_back(family_zones.point_keys(i, xs, ys, std::span(&all, 1)));
  family_zones.add_edge_contacts(edges, family_keys);
  expect_same_keys(family_keys, keys, kappas);
  std::vector<ZoneFreeLengths> lengths(kappas.size());
  free_lengths_from_keys(kappas, z, keys, lengths);
  int clear = 0;
  for (std::size_t i = 0; i < kappas.size(); ++i) {
    const ZoneFreeLengths alone = free_lengths(kappas[i], z, xs, ys, edges);
    EXPECT_EQ(lengths[i].collision, alone.collision) << "kappa " << kappas[i];
    EXPECT_EQ(lengths[i].warning, alone.warning) << "kappa " << kappas[i];
    clear += alone.collision == z.collision.length;
  }
  EXPECT_GT(clear, 0);                                  // some tentacles are clear
  EXPECT_LT(clear, static_cast<int>(kappas.size()));  // and some are not
}

// The edges' keys of many tentacles at once (lanes of a vectorized pass,
// the constants worked out per call or once for the family in TentacleZones,
// chunks of sixteen, edges tested lane by lane where few tentacles need them
// and all at once where many do) give each tentacle's own free length
// against each edge: walls alongside that every band of one side reaches,
// pieces across, short pieces anywhere, straight and turning tentacles, more
// of them than one chunk holds.
TEST(ZonesProperty, EdgeContactsOfManyTentaclesAtOnceEqualEachTentacleAlone) {
  std::mt19937 gen(13);
  std::uniform_real_distribution<double> u(-3.5, 3.5), side(0.2, 1.2);
  const ZoneConfig z;
  const TentacleFamily family{0.5, 1.6, 15};
  std::vector<double> kappas{0.0, 1e-12, 3.0, -3.0, 0.05};
  for (int k = 0; k < family.n; ++k) kappas.push_back(family.curvature(k));
  const double inf = std::numeric_limits<double>::infinity();
  const TentacleZones family_zones(kappas, z);
  int contacts = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Segment> edges;
    const double left = side(gen), right = -side(gen);
    edges.push_back({{-2.0, left}, {6.0, left + 0.2 * u(gen) / 3.5}});  // walls from behind to ahead
    edges.push_back({{-2.0, right}, {6.0, right}});
    edges.push_back({{u(gen), u(gen)}, {u(gen), u(gen)}});  // anywhere, any length
    const Vec2 at{std::abs(u(gen)), u(gen)};
    edges.push_back({at, at + Vec2{0.1, 0.05}});  // a short piece
    std::vector<ZoneContactKeys> keys(kappas.size(), ZoneContactKeys{inf, inf});
    add_edge_contacts(kappas, z, edges, keys);
    // The family's constants worked out once give the same keys.
    std::vector<ZoneContactKeys> family_keys(kappas.size(), ZoneContactKeys{inf, inf});
    family_zones.add_edge_contacts(edges, family_keys);
    expect_same_keys(family_keys, keys, kappas);
    if (::testing::Test::HasFailure()) return;
    std::vector<ZoneFreeLengths> lengths(kappas.size());
    free_lengths_from_keys(kappas, z, keys, lengths);
    for (std::size_t i = 0; i < kappas.size(); ++i) {
      double want_s = z.collision.length, want_b = z.warning.length;
      for (const Segment& e : edges) {
        want_s = std::min(want_s, free_length(kappas[i], z.collision, e));
        want_b = std::min(want_b, free_length(kappas[i], z.warning, e));
      }
      ASSERT_NEAR(lengths[i].collision, want_s, 1e-12) << "trial " << trial << " kappa " << kappas[i];
      ASSERT_NEAR(lengths[i].warning, want_b, 1e-12) << "trial " << trial << " kappa " << kappas[i];
      contacts += want_b < z.warning.length;
    }
  }
  EXPECT_GT(contacts, 1000);  // most tentacles of most trials meet an edge
}

TEST(ZonesStraight, WallAlongsideIsClearUntilItNarrows) {
  EXPECT_EQ(free_length(0.0, kBand, Segment{{-1.0, 0.3}, {5.0, 0.3}}), kBand.length);
  // A wall closing in from y = 0.5 at x = 0 to y = 0 at x = 1 meets the band at x = 0.5.
  EXPECT_NEAR(free_length(0.0, kBand, Segment{{0.0, 0.5}, {1.0, 0.0}}), 0.5, 1e-12);
}

// Exact against brute force on random layouts: circles and segments, left,
// right and straight tentacles, tight and wide.
TEST(ZonesProperty, ExactMatchesBruteForce) {
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> u(-2.5, 2.5), ur(0.05, 0.6);
  const double curvatures[] = {0.0, 2.0, -2.0, 0.7, -0.3, 1.25};
  const Band band{0.5, 2.0};
  int hits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double kappa = curvatures[trial % 6];
    const Circle c{{u(gen), u(gen)}, ur(gen)};
    const double exact = free_length(kappa, band, c);
    const double ref = brute_force(kappa, band, [&](const Segment& x) { return distance_to_segment(c.center, x) <= c.radius; });
    EXPECT_NEAR(exact, ref, 5e-4) << "circle (" << c.center.x << ", " << c.center.y << ") r " << c.radius << " kappa " << kappa;
    const Segment s{{u(gen), u(gen)}, {u(gen), u(gen)}};
    const double exact_s = free_length(kappa, band, s);
    const double ref_s = brute_force(kappa, band, [&](const Segment& x) { return segments_touch(x, s); });
    EXPECT_NEAR(exact_s, ref_s, 5e-4) << "segment kappa " << kappa;
    hits += exact < band.length;
  }
  EXPECT_GT(hits, 30);  // the layouts do exercise contacts
}

// The free length of `band` along curvature `kappa` against points, one by
// one with atan2: the reference for the vectorized point version.
double scalar_point_reference(double kappa, const Band& band, const std::vector<float>& xs, const std::vector<float>& ys) {
  double best = band.length;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const Vec2 p{xs[i], ys[i]};
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    if (kappa == 0.0) {
      if (std::abs(p.y) <= 0.5 * band.width && p.x >= 0 && p.x <= band.length) best = std::min(best, p.x);
      continue;
    }
    const double R = 1.0 / std::abs(kappa);
    const Vec2 q{p.x, kappa > 0 ? p.y : -p.y};
    const double d = norm(q - Vec2{0, R});
    if (d < R - 0.5 * band.width || d > R + 0.5 * band.width) continue;
    double psi = std::atan2(q.x, R - q.y);
    if (psi < 0) psi += 2 * M_PI;
    if (psi * R <= band.length) best = std::min(best, psi * R);
  }
  return best;
}

// The vectorized point version against the scalar reference.
TEST(ZonesProperty, PointCloudMatchesScalarReference) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  std::vector<float> xs(500), ys(500);
  for (std::size_t i = 0; i < xs.size(); ++i) xs[i] = u(gen), ys[i] = u(gen);
  const ZoneConfig z;
  for (double kappa : {0.0, 2.0, -2.0, 0.5, -0.8, 1.0 / 5.0}) {
    const ZoneFreeLengths f = free_lengths(kappa, z, xs, ys);
    EXPECT_NEAR(f.collision, scalar_point_reference(kappa, z.collision, xs, ys), 2e-4) << "kappa " << kappa;
    EXPECT_NEAR(f.warning, scalar_point_reference(kappa, z.warning, xs, ys), 2e-4) << "kappa " << kappa;
  }
}

// Sparse scans, as a vehicle's are (a few returns among beams that see
// nothing), so that the first contact often comes from one point alone: the
// blocks the vectorized pass skips must never hold it. Every curvature of the
// reference family and beyond, points anywhere within the zones' reach.
TEST(ZonesProperty, SparseScansMatchTheScalarReference) {
  std::mt19937 gen(11);
  std::uniform_real_distribution<float> u(-3.6f, 3.6f), coin(0.0f, 1.0f);
  const ZoneConfig z;
  const TentacleFamily family{0.5, 1.6, 15};
  std::vector<double> kappas{3.0, -3.0, 0.05, -0.05};
  for (int k = 0; k < family.n; ++k) kappas.push_back(family.curvature(k));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  int contacts = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<float> xs(360, nan), ys(360, nan);
    for (int i = 0; i < 360; ++i)
      if (coin(gen) < 0.01f) xs[i] = u(gen), ys[i] = u(gen);
    for (double kappa : kappas) {
      const ZoneFreeLengths f = free_lengths(kappa, z, xs, ys);
      const double want_s = scalar_point_reference(kappa, z.collision, xs, ys), want_b = scalar_point_reference(kappa, z.warning, xs, ys);
      ASSERT_NEAR(f.collision, want_s, 2e-4) << "trial " << trial << " kappa " << kappa;
      ASSERT_NEAR(f.warning, want_b, 2e-4) << "trial " << trial << " kappa " << kappa;
      contacts += want_b < z.warning.length;
    }
  }
  EXPECT_GT(contacts, 1000);  // the scans do touch the zones, often
}

TEST(ZonesPoints, NonFinitePointsAreIgnored) {
  const float xs[] = {NAN, INFINITY, 1.0f}, ys[] = {0.0f, 0.0f, NAN};
  const ZoneConfig z;
  const ZoneFreeLengths f = free_lengths(0.0, z, xs, ys);
  EXPECT_EQ(f.collision, z.collision.length);
  EXPECT_EQ(free_lengths(1.0, z, xs, ys).warning, z.warning.length);
}

// Eq. (4) with the precedence of DESIGN.md.
TEST(ZoneClass, EachBranchOfEquation4) {
  EXPECT_EQ(classify({}), ZoneClass::clear);
  EXPECT_EQ(zone_reward(ZoneClass::clear), 1.0);
  ZoneContacts c;
  c.warning_obstacle = true;
  EXPECT_EQ(classify(c), ZoneClass::warning_obstacle);
  EXPECT_EQ(zone_reward(classify(c)), 0.0);
  c.warning_edge = true;  // an edge in D_b outranks an obstacle in D_b
  EXPECT_EQ(classify(c), ZoneClass::warning_edge);
  EXPECT_EQ(zone_reward(classify(c)), -0.1);
  c.collision_obstacle = true;
  EXPECT_EQ(classify(c), ZoneClass::collision);
  EXPECT_EQ(zone_reward(classify(c)), -1.5);
  ZoneContacts edge_only;
  edge_only.collision_edge = true;
  EXPECT_EQ(classify(edge_only), ZoneClass::collision);
  ZoneContacts warn_edge_only;
  warn_edge_only.warning_edge = true;
  EXPECT_EQ(zone_reward(classify(warn_edge_only)), -0.1);
}

// The pruning of the point pass is exact only if no point the pass would
// count lies farther along its ray than farthest_along_ray says: checked on
// a 1 mm grid along random rays, with the pass itself (one point at a time)
// as the judge of what is in the band; and the bound is tight to the grid.
TEST(FarthestAlongRay, NoPointOfTheBandLiesFartherAndTheFarthestIsReached) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const TentacleFamily fam;
  int hit = 0, missed = 0;
  for (int q = 0; q < 400; ++q) {
    const double curvature = q % 4 == 0 ? 0.0 : (q % 4 == 1 ? fam.curvature(q % fam.n) : (unit(rng) - 0.5) * 6.0);
    const Band band{0.3 + 0.6 * unit(rng), 0.5 + 3.0 * unit(rng)};
    const ZoneConfig judge{band, band};
    const Vec2 origin{0.6 * unit(rng) - 0.2, 0.4 * unit(rng) - 0.2};
    const double angle = (unit(rng) - 0.5) * 2.0 * M_PI;
    const Vec2 u = direction(angle);
    const double reach = farthest_along_ray(curvature, band, origin, u);
    double farthest = -std::numeric_limits<double>::infinity();
    for (double t = 0.0; t < band.length + band.width + 1.0; t += 1e-3) {
      const float x = static_cast<float>(origin.x + t * u.x), y = static_cast<float>(origin.y + t * u.y);
      if (free_lengths(curvature, judge, std::span(&x, 1), std::span(&y, 1)).warning < band.length) farthest = t;
    }
    if (std::isfinite(reach)) ++hit;
    else ++missed;
    ASSERT_LE(farthest, reach + 1e-5) << "ray " << q << " curvature " << curvature;
    if (std::isfinite(reach)) {
      ASSERT_GE(farthest, reach - 2e-3) << "ray " << q << " curvature " << curvature;
    }
  }
  EXPECT_GT(hit, 100);  // both kinds of ray were tried
  EXPECT_GT(missed, 20);
}

TEST(ZoneConfig, ValidateRequiresTheWarningZoneToContainTheCollisionZone) {
  EXPECT_TRUE(ZoneConfig{}.validate().ok());
  EXPECT_FALSE((ZoneConfig{{0.9, 1.5}, {0.8, 3.0}}).validate().ok());
  EXPECT_FALSE((ZoneConfig{{0.5, -1.0}, {0.8, 3.0}}).validate().ok());
}

}  // namespace
}  // namespace agv
