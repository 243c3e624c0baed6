#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "agv/state_builder.hpp"
#include "agv/testing/alloc_counter.hpp"

namespace agv {
namespace {

GlobalPath straight_path() {
  const std::vector<Vec2> pts{{0, 0}, {20, 0}};
  return *GlobalPath::create(pts, 2.0);
}

struct Fixture : ::testing::Test {
  StateSpec spec;
  GlobalPath path = straight_path();
  std::vector<float> ranges = std::vector<float>(spec.laser.beams, std::numeric_limits<float>::infinity());
  std::vector<float> state = std::vector<float>(spec.size());
};

TEST(StateSpec, SizeAndLayout) {
  const StateSpec spec;
  EXPECT_EQ(spec.size(), 12 + 2 * 15 + 4 + 2 + 4);
  EXPECT_EQ(spec.free_length_offset(), 12);
  EXPECT_EQ(spec.ego_offset(), 42);
  EXPECT_TRUE(spec.validate().ok());
}

TEST(StateSpec, HashIsStableAndSensitive) {
  const StateSpec a, b;
  EXPECT_EQ(a.hash(), b.hash());
  EXPECT_EQ(hash_to_hex(a.hash()).size(), 18u);
  // The default spec's hash is part of the model contract: a change here
  // means every shipped model must be retrained or its spec migrated.
  EXPECT_EQ(hash_to_hex(a.hash()), "0x08aa8e8b721d09b4");
  StateSpec c;
  c.sectors = 16;
  EXPECT_NE(a.hash(), c.hash());
  StateSpec d;
  d.zones.warning.width = 0.81;
  EXPECT_NE(a.hash(), d.hash());
  StateSpec e;
  e.tentacles.rho = 1.61;
  EXPECT_NE(a.hash(), e.hash());
}

// The scan of the aisle's walls (the path's edges) from `pose`, ray cast.
std::vector<float> scan_of_edges(const StateSpec& spec, const GlobalPath& path, const Pose2& pose) {
  const LaserConfig& l = spec.laser;
  std::vector<float> r(l.beams, std::numeric_limits<float>::infinity());
  const Vec2 origin = to_world(pose, l.mount);
  for (int i = 0; i < l.beams; ++i) {
    const double a = pose.theta + l.mount_yaw + l.angle(i);
    for (const Segment& e : path.edges())
      if (auto t = ray_segment(origin, {std::cos(a), std::sin(a)}, e); t && *t < l.range_max && *t < r[i]) r[i] = static_cast<float>(*t);
  }
  return r;
}

TEST_F(Fixture, EmptyAisleOnThePathCentre) {
  StateBuilder b(spec);
  b.set_lane_returns(false);
  ASSERT_TRUE(b.build({ranges, Pose2{2, 0, 0}, 0.5, &path, -1}, state).ok());
  for (int i = 0; i < spec.sectors; ++i) EXPECT_EQ(state[i], 1.0f);  // nothing seen
  const int mid = spec.tentacles.middle();
  const float* free_s = state.data() + spec.free_length_offset();
  const float* free_b = free_s + spec.tentacles.n;
  EXPECT_EQ(free_s[mid], 1.0f);  // straight ahead is clear
  EXPECT_EQ(free_b[mid], 1.0f);
  EXPECT_LT(free_s[0], 1.0f);    // the tightest left turn meets the left wall
  EXPECT_LT(free_s[spec.tentacles.n - 1], 1.0f);
  EXPECT_NEAR(free_s[0], free_s[spec.tentacles.n - 1], 1e-6);  // symmetric aisle
  const float* ego = state.data() + spec.ego_offset();
  EXPECT_FLOAT_EQ(ego[0], 1.0f);   // speed / speed_max
  EXPECT_FLOAT_EQ(ego[1], 0.0f);   // sin heading error
  EXPECT_FLOAT_EQ(ego[2], 1.0f);   // cos heading error
  EXPECT_FLOAT_EQ(ego[3], 0.0f);   // lateral
  EXPECT_FLOAT_EQ(ego[4], 0.5f);   // left edge 1 m / 2 m
  EXPECT_FLOAT_EQ(ego[5], 0.5f);
  EXPECT_FLOAT_EQ(ego[6], 1.0f);   // p_target = lookahead straight ahead
  EXPECT_FLOAT_EQ(ego[7], 0.0f);
  EXPECT_NEAR(ego[8], (1.5 + 0.5) / 1.5, 1e-6);
}

TEST_F(Fixture, OffsetAndHeadingErrorShowInEgoFeatures) {
  StateBuilder b(spec);
  ASSERT_TRUE(b.build({ranges, Pose2{2, 0.5, 0.3}, 0.0, &path, -1}, state).ok());
  const float* ego = state.data() + spec.ego_offset();
  EXPECT_NEAR(ego[1], std::sin(0.3), 1e-6);
  EXPECT_NEAR(ego[2], std::cos(0.3), 1e-6);
  EXPECT_NEAR(ego[3], 0.5, 1e-6);
  EXPECT_NEAR(ego[4], 0.25, 1e-6);  // 0.5 m to the left edge
  EXPECT_NEAR(ego[5], 0.75, 1e-6);
  EXPECT_LT(ego[7], 0.0f);          // the target is to the right of the body
  // Facing back down the aisle, turned past a right angle either way.
  for (const double theta : {-2.8, 2.8}) {
    ASSERT_TRUE(b.build({ranges, Pose2{2, 0.0, theta}, 0.0, &path, -1}, state).ok());
    EXPECT_NEAR(ego[1], std::sin(theta), 1e-6) << theta;
    EXPECT_NEAR(ego[2], std::cos(theta), 1e-6) << theta;
  }
}

TEST_F(Fixture, ObstacleAheadShortensTheStraightTentacle) {
  // A return 1.0 m ahead of the scanner (at x = 0.3 + 1.0 in the body frame).
  const int mid_beam = spec.laser.beams / 2;
  ranges[mid_beam] = 1.0f;
  StateBuilder b(spec);
  ASSERT_TRUE(b.build({ranges, Pose2{2, 0, 0}, 0.5, &path, -1}, state).ok());
  const float* free_s = state.data() + spec.free_length_offset();
  const double beam_angle = spec.laser.angle(mid_beam);
  EXPECT_NEAR(free_s[spec.tentacles.middle()], (0.3 + std::cos(beam_angle)) / spec.zones.collision.length, 1e-5);
  const int sector = mid_beam * spec.sectors / spec.laser.beams;
  EXPECT_NEAR(state[sector], 1.0 / spec.laser.range_max, 1e-6);
}

// REP 117: an invalid reading is not an obstacle. Isolated ones are dropped;
// a sector mostly invalid is blind, and unknown is occupied.
TEST_F(Fixture, IsolatedBadBeamsAreDroppedABlindSectorIsOccupied) {
  const int mid = spec.laser.beams / 2;
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), 0.0f, -std::numeric_limits<float>::infinity(), 0.04f}) {
    ranges.assign(ranges.size(), std::numeric_limits<float>::infinity());
    ranges[mid] = bad;  // one bad beam straight ahead
    StateBuilder b(spec);
    ASSERT_TRUE(b.build({ranges, Pose2{2, 0, 0}, 0.5, &path, -1}, state).ok());
    for (float v : state) EXPECT_TRUE(std::isfinite(v));
    EXPECT_EQ(state[spec.free_length_offset() + spec.tentacles.middle()], 1.0f) << bad << ": straight ahead is still clear";
    EXPECT_EQ(b.blind_sectors(), 0);
  }
  // Every other beam of the sector ahead invalid (50 % > 25 %): blind.
  ranges.assign(ranges.size(), std::numeric_limits<float>::infinity());
  const int sector = mid * spec.sectors / spec.laser.beams;
  for (int i = 0; i < spec.laser.beams; ++i)
    if (i * spec.sectors / spec.laser.beams == sector && i % 2 == 0) ranges[i] = std::numeric_limits<float>::quiet_NaN();
  StateBuilder b(spec);
  ASSERT_TRUE(b.build({ranges, Pose2{2, 0, 0}, 0.5, &path, -1}, state).ok());
  EXPECT_EQ(b.blind_sectors(), 1);
  EXPECT_LT(state[spec.free_length_offset() + spec.tentacles.middle()], 0.5f) << "unknown is occupied";
  EXPECT_NEAR(state[sector], spec.laser.range_min / spec.laser.range_max, 1e-6);
}

TEST_F(Fixture, RejectsMismatchedInputs) {
  StateBuilder b(spec);
  std::vector<float> short_scan(10, 1.0f);
  EXPECT_EQ(b.build({short_scan, Pose2{}, 0.5, &path, -1}, state).code(), StatusCode::invalid_argument);
  std::vector<float> small_state(3);
  EXPECT_FALSE(b.build({ranges, Pose2{}, 0.5, &path, -1}, small_state).ok());
  EXPECT_FALSE(b.build({ranges, Pose2{}, 0.5, nullptr, -1}, state).ok());
  EXPECT_FALSE(b.build({ranges, Pose2{NAN, 0, 0}, 0.5, &path, -1}, state).ok());
}

TEST_F(Fixture, BuildAllocatesNothingAfterPrepare) {
  StateBuilder b(spec);
  b.prepare(path);
  ranges[100] = 2.0f;
  ASSERT_TRUE(b.build({ranges, Pose2{2, 0.1, 0.05}, 0.5, &path, -1}, state).ok());  // warm
  const std::size_t before = testing::allocations();
  for (int i = 0; i < 100; ++i) {
    const Status s = b.build({ranges, Pose2{2.0 + 0.01 * i, 0.1, 0.05}, 0.5, &path, -1}, state);
    ASSERT_TRUE(s.ok());
  }
  EXPECT_EQ(testing::allocations() - before, 0u);
}

TEST_F(Fixture, GoalCapsTheTarget) {
  StateBuilder b(spec);
  ASSERT_TRUE(b.build({ranges, Pose2{2, 0, 0}, 0.5, &path, 2.5}, state).ok());
  const float* ego = state.data() + spec.ego_offset();
  EXPECT_NEAR(ego[6], 0.5 / 1.5, 1e-6);  // the goal 0.5 m ahead, not the 1.5 m lookahead
}

// --- state v2: motion ----------------------------------------------------------

// The ranges of the default laser at `pose` seeing one circle.
std::vector<float> scan_of_circle(const StateSpec& spec, const Pose2& pose, Vec2 centre, double radius) {
  const LaserConfig& l = spec.laser;
  std::vector<float> r(l.beams, std::numeric_limits<float>::infinity());
  const Vec2 origin = to_world(pose, l.mount);
  for (int i = 0; i < l.beams; ++i) {
    const double a = pose.theta + l.mount_yaw + l.angle(i);
    const Vec2 d{std::cos(a), std::sin(a)};
    const Vec2 oc = centre - origin;
    const double t = dot(oc, d), q = dot(oc, oc) - t * t;
    if (t > 0 && q <= radius * radius) r[i] = static_cast<float>(t - std::sqrt(radius * radius - q));
  }
  return r;
}

// On lines on the floor (an empty scan) the lane reads as the walled aisle
// the model trained in: the same sector minima as the walls' own scan, from
// the centre, off-centre and turned; and walls nearer than the lane stay.
TEST(LaneReturns, AnEmptyScanWithTheLaneInItReadsAsTheWalledAisle) {
  const StateSpec spec;
  const GlobalPath straight = straight_path();
  const std::vector<Vec2> bend_pts = [] {
    std::vector<Vec2> p;
    for (int i = 0; i <= 60; ++i) p.push_back({4.0 * std::sin(i * 0.025), 4.0 - 4.0 * std::cos(i * 0.025)});
    return p;
  }();
  const GlobalPath bend = *GlobalPath::create(bend_pts, 2.0);
  const std::vector<float> empty(spec.laser.beams, std::numeric_limits<float>::infinity());
  std::vector<float> lane(spec.size()), walls(spec.size());
  for (const auto& [path, pose] : {std::pair{&straight, Pose2{2, 0, 0}}, std::pair{&straight, Pose2{5, 0.6, 0.4}},
                                   std::pair{&straight, Pose2{8, -0.5, -2.5}}, std::pair{&bend, Pose2{1.0, 0.1, 0.3}}}) {
    StateBuilder with(spec), without(spec);
    without.set_lane_returns(false);
    ASSERT_TRUE(with.build({empty, pose, 0.5, path, -1}, lane).ok());
    ASSERT_TRUE(without.build({scan_of_edges(spec, *path, pose), pose, 0.5, path, -1}, walls).ok());
    for (int k = 0; k < spec.sectors; ++k) EXPECT_NEAR(lane[k], walls[k], 2e-4) << "sector " << k << " at x " << pose.x;
    for (int i = spec.sectors; i < spec.size(); ++i) EXPECT_EQ(lane[i], walls[i]) << i;  // the rest of S does not change
  }
  // Something nearer than the lane keeps its reading.
  StateBuilder b(spec);
  const Pose2 pose{2, 0, 0};
  ASSERT_TRUE(b.build({scan_of_circle(spec, pose, {3.5, 0.0}, 0.3), pose, 0.5, &straight, -1}, lane).ok());
  EXPECT_NEAR(lane[spec.sectors / 2] * spec.laser.range_max, 3.5 - 0.3 - 2.3, 0.01);
}

TEST(StateSpec, Version2AddsMotionAndLeavesVersion1AsItWas) {
  const StateSpec v1, v2 = StateSpec{}.with_version(2);
  EXPECT_EQ(hash_to_hex(v1.hash()), "0x08aa8e8b721d09b4") << "v1 models keep loading";
  EXPECT_NE(v1.hash(), v2.hash());
  EXPECT_EQ(v2.size(), v1.size() + v1.sectors);
  EXPECT_EQ(v2.motion_offset(), v1.size()) << "v1 is a prefix of v2";
  EXPECT_TRUE(v2.validate().ok());
  EXPECT_FALSE(StateSpec{}.with_version(3).validate().ok());
}

TEST(StateBuilderMotion, SomethingClosingInShowsAsANegativeRateAndAGapResetsIt) {
  const StateSpec spec = StateSpec{}.with_version(2);
  const GlobalPath path = straight_path();
  StateBuilder b(spec);
  b.set_lane_returns(false);  // the lane's edges would hide the person 6 m ahead in the sector's minimum
  std::vector<float> state(spec.size());
  const Pose2 pose{2, 0, 0};  // standing still; a person walks at it at 1 m/s
  auto at = [&](double x, double stamp) {
    const auto scan = scan_of_circle(spec, pose, {x, 0.0}, 0.3);
    EXPECT_TRUE(b.build({scan, pose, 0.0, &path, -1, stamp}, state).ok());
  };
  const int ahead = spec.sectors / 2;  // the sector straight ahead
  at(6.0, 10.0);
  EXPECT_EQ(state[spec.motion_offset() + ahead], 0.0f) << "no previous scan";
  at(5.9, 10.1);
  EXPECT_NEAR(state[spec.motion_offset() + ahead], -1.0 / spec.rate_scale, 0.05);
  EXPECT_NEAR(b.sector_closing()[ahead], 1.0, 0.1);
  for (int k = 0; k < spec.sectors; ++k) {
    if (k != ahead && k != ahead - 1) {
      EXPECT_EQ(state[spec.motion_offset() + k], 0.0f) << "sector " << k << " saw nothing";
    }
  }
  at(5.8, 11.0);  // 0.9 s later: more than max_gap
  EXPECT_EQ(state[spec.motion_offset() + ahead], 0.0f);
  at(5.7, 10.5);  // the clock went back
  EXPECT_EQ(state[spec.motion_offset() + ahead], 0.0f);
}

TEST(StateBuilderMotion, ADrivingAgvDoesNotSeeAStandingObstacleCloseIn) {
  const StateSpec spec = StateSpec{}.with_version(2);
  const GlobalPath path = straight_path();
  StateBuilder b(spec);
  std::vector<float> state(spec.size());
  for (int i = 0; i < 3; ++i) {
    const Pose2 pose{2.0 + 0.05 * i, 0, 0};  // 0.5 m/s towards a box at x = 4
    const auto scan = scan_of_circle(spec, pose, {4.0, 0.0}, 0.3);
    ASSERT_TRUE(b.build({scan, pose, 0.5, &path, -1, 0.1 * i}, state).ok());
  }
  const int ahead = spec.sectors / 2;
  EXPECT_NEAR(state[spec.motion_offset() + ahead], -0.5 / spec.rate_scale, 0.05) << "the range closes at the AGV's speed";
  EXPECT_NEAR(b.sector_closing()[ahead], 0.0, 0.05) << "but the box itself does not move";
}

// Something passing the standing AGV's flank along the aisle steps in front
// of the wall behind it: its sector's nearest return jumps nearer, which
// sector_closing reads as closing fast; sector_approach matches it to where
// it was a scan ago and reads at most its own speed. A person walking at the
// flank approaches at their speed in both.
TEST(StateBuilderMotion, SomethingPassingBesideClosesItsSectorButDoesNotApproach) {
  const StateSpec spec;
  const GlobalPath path = straight_path();
  const Pose2 pose{2, 0, 0};
  const auto run = [&](Vec2 from, Vec2 velocity) {
    StateBuilder b(spec);
    b.set_lane_returns(false);  // the walls come as laser returns below
    std::vector<float> state(spec.size());
    double closing = 0.0, approach = 0.0;
    for (int i = 0; i < 8; ++i) {
      std::vector<float> scan = scan_of_edges(spec, path, pose);
      const auto thing = scan_of_circle(spec, pose, from + (0.1 * i) * velocity, 0.25);
      for (std::size_t j = 0; j < scan.size(); ++j) scan[j] = std::min(scan[j], thing[j]);
      EXPECT_TRUE(b.build({scan, pose, 0.0, &path, -1, 0.1 * i}, state).ok());
      for (int k = 0; k < spec.sectors; ++k) {
        if (std::abs(b.sector_angle(k)) < 0.7) continue;  // beside
        closing = std::max(closing, double{b.sector_closing()[k]});
        approach = std::max(approach, double{b.sector_approach(k)});
        EXPECT_LE(b.sector_approach(k), b.sector_closing()[k]) << "at most the sector's closing speed";
      }
    }
    return std::pair{closing, approach};
  };
  const auto [passing_closing, passing_approach] = run({3.0, 0.6}, {-0.5, 0.0});  // a cart along the aisle, past the left flank
  EXPECT_GT(passing_closing, 1.0) << "it steps in front of the wall";
  EXPECT_LT(passing_approach, 0.55) << "but comes no faster than it drives (0.5 m/s, towards the scanner only before it is abeam)";
  const auto [walking_closing, walking_approach] = run({2.5, 1.3}, {0.0, -1.0});  // a person walking at the left flank
  EXPECT_NEAR(walking_approach, 1.0, 0.25);
  EXPECT_GT(walking_closing, 0.75);
}

// The AGV's own turn is taken out of the closing speeds when its pose
// changes as its speed says; a pose held fixed (the path in the body frame)
// falls back to its speed alone.
TEST(StateBuilderMotion, TurningPastAStandingObstacleIsNotClosingIn) {
  const StateSpec spec;
  const GlobalPath path = straight_path();
  StateBuilder b(spec);
  b.set_lane_returns(false);
  std::vector<float> state(spec.size());
  // 0.5 m/s on an arc of radius 0.5 m (1 rad/s) past a box 1 m ahead, 0.8 m left.
  double most = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double a = 0.1 * i;  // heading [rad], 0.05 m of arc a step
    const Pose2 pose{2.0 + 0.5 * std::sin(a), 0.5 * (1.0 - std::cos(a)), a};
    ASSERT_TRUE(b.build({scan_of_circle(spec, pose, {3.2, 0.8}, 0.3), pose, 0.5, &path, -1, 0.1 * i}, state).ok());
    if (i > 0) {
      EXPECT_TRUE(b.own_motion_exact()) << i;
      for (const float c : b.sector_closing()) most = std::max(most, double{c});
    }
  }
  EXPECT_LT(most, 0.1) << "a standing box does not close in, however the AGV turns";
  // The same scans with the pose held at the start: the speed is all there is.
  StateBuilder fixed(spec);
  for (int i = 0; i < 2; ++i) {
    const double a = 0.1 * i;
    const Pose2 moved{2.0 + 0.5 * std::sin(a), 0.5 * (1.0 - std::cos(a)), a};
    ASSERT_TRUE(fixed.build({scan_of_circle(spec, moved, {3.2, 0.8}, 0.3), Pose2{2.0, 0.0, 0.0}, 0.5, &path, -1, 0.1 * i}, state).ok());
  }
  EXPECT_FALSE(fixed.own_motion_exact());
  // Held fixed too, but with the measured yaw rate: the turn is taken out from it.
  StateBuilder rated(spec);
  rated.set_lane_returns(false);
  double most_rated = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double a = 0.1 * i;
    const Pose2 moved{2.0 + 0.5 * std::sin(a), 0.5 * (1.0 - std::cos(a)), a};
    const std::vector<float> scan = scan_of_circle(spec, moved, {3.2, 0.8}, 0.3);  // outlives the observation's span
    Observation obs{scan, Pose2{2.0, 0.0, 0.0}, 0.5, &path, -1, 0.1 * i};
    obs.yaw_rate = 1.0;
    ASSERT_TRUE(rated.build(obs, state).ok());
    if (i > 0) {
      EXPECT_TRUE(rated.own_motion_exact()) << i;
      for (const float c : rated.sector_closing()) most_rated = std::max(most_rated, double{c});
    }
  }
  EXPECT_LT(most_rated, 0.1) << "the arc from speed and yaw rate";
}

}  // namespace
}  // namespace agv

namespace agv {
namespace {

// The free lengths the builder gives equal those of every wall and every
// return taken one by one, with no pruning: on a turn, from many poses, for
// tentacles of every curvature (the pruning by the near-wall grid, the
// annulus bound and the D_s-inside-D_b skip must change nothing).
TEST(RangeLimits, FloatLimitsReadEveryFloatAsTheDoubleLimitsDo) {
  LaserConfig cfg;
  for (const double range_min : {0.05, 0.7, 0.9}) {  // floats above and below the double limit
    cfg.range_min = range_min, cfg.range_max = 8.0 + range_min;
    const RangeLimits limits(cfg);
    for (const double limit : {cfg.range_min, cfg.range_max}) {
      float r = static_cast<float>(limit);
      for (int i = 0; i < 8; ++i) r = std::nextafter(r, 0.0f);
      for (int i = 0; i < 16; ++i, r = std::nextafter(r, 100.0f)) {
        EXPECT_EQ(limits.unknown(r), !(static_cast<double>(r) >= cfg.range_min)) << r;
        if (!limits.unknown(r)) {
          EXPECT_EQ(limits.no_return(r), static_cast<double>(r) >= cfg.range_max) << r;
        }
      }
    }
    EXPECT_TRUE(limits.unknown(std::numeric_limits<float>::quiet_NaN()));
    EXPECT_TRUE(limits.unknown(-1.0f));
    EXPECT_TRUE(limits.no_return(std::numeric_limits<float>::infinity()));
  }
}

TEST(StateBuilderExact, FreeLengthsEqualTheBruteForceOverEveryWallAndReturn) {
  std::vector<Vec2> pts{{0, 0}, {4, 0}};
  for (int i = 1; i <= 60; ++i) pts.push_back({4 + 3 * std::sin(i * M_PI / 120), 3 - 3 * std::cos(i * M_PI / 120)});
  pts.push_back({7, 8});
  const GlobalPath path = *GlobalPath::create(pts, 2.0);
  const StateSpec spec;
  StateBuilder builder(spec);
  builder.prepare(path);
  std::vector<float> ranges(spec.laser.beams), state(spec.size());
  std::uint64_t seed = 12345;
  auto uniform = [&](double lo, double hi) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  for (int q = 0; q < 600; ++q) {
    const double s = uniform(0.0, path.length());
    const Vec2 p = path.point_at(s) + uniform(-0.6, 0.6) * left_normal(path.tangent_at(s));
    const Pose2 pose{p.x, p.y, std::atan2(path.tangent_at(s).y, path.tangent_at(s).x) + uniform(-0.5, 0.5)};
    // A third of the poses see walls only, a third a few returns, a third
    // returns on every beam out to the laser's range: most beyond a zone's
    // reach (the builder drops those), some just inside it.
    const double share = q % 3 == 0 ? 0.0 : (q % 3 == 1 ? 0.02 : 1.0);
    const double farthest = q % 3 == 2 ? spec.laser.range_max : 4.0;
    for (float& r : ranges) r = uniform(0.0, 1.0) < share ? static_cast<float>(uniform(0.2, farthest)) : std::numeric_limits<float>::infinity();
    ASSERT_TRUE(builder.build({ranges, pose, 0.5, &path}, state).ok());
    for (double curvature : {-2.0, -0.7, -0.1, 0.0, 0.3, 1.1, 2.0}) {
      ZoneFreeLengths want = free_lengths(curvature, spec.zones, builder.points_x(), builder.points_y());
      for (const Segment& e : path.edges()) {
        const Segment b{to_body(pose, e.a), to_body(pose, e.b)};
        want.collision = std::min(want.collision, free_length(curvature, spec.zones.collision, b));
        want.warning = std::min(want.warning, free_length(curvature, spec.zones.warning, b));
      }
      const ZoneFreeLengths got = builder.free_lengths_for(curvature);
      // Equal but for rounding: the walls reach the builder through its own
      // transform into the body frame (a pruned wall would be centimetres off).
      ASSERT_NEAR(got.collision, want.collision, 1e-12) << "pose " << q << " curvature " << curvature;
      ASSERT_NEAR(got.warning, want.warning, 1e-12) << "pose " << q << " curvature " << curvature;
    }
  }
}

}  // namespace
}  // namespace agv
