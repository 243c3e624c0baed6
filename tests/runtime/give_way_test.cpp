#include "agv/give_way.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "agv/movers.hpp"
#include "agv/state_builder.hpp"
#include "agv/testing/alloc_counter.hpp"
#include "scans.hpp"

namespace agv {
namespace {

// Scans of a scene, built into states 0.1 s apart as a vehicle sees them,
// along the straight path y = 0 of a 2 m aisle (left of it: y > 0).
struct Scene {
  StateSpec spec;
  GlobalPath path = *GlobalPath::create(std::vector<Vec2>{{-5, 0}, {20, 0}}, 2.0);
  StateBuilder builder{spec};
  std::vector<float> state = std::vector<float>(static_cast<std::size_t>(spec.size()));
  double stamp = 10.0;

  void see(const Pose2& pose, double speed, const std::vector<Circle>& circles) {
    const auto ranges = testing::scan_of(spec.laser, pose, circles);
    ASSERT_TRUE(builder.build({ranges, pose, speed, &path, -1.0, stamp}, state).ok());
    stamp += 0.1;
  }
};

// The mover whose centroid lies nearest `p` (body frame), if any within 0.5 m.
const Mover* mover_near(const MoverTracker& t, Vec2 p) {
  const Mover* best = nullptr;
  for (const Mover& m : t.movers())
    if (norm(m.centroid - p) < 0.5 && (!best || norm(m.centroid - p) < norm(best->centroid - p))) best = &m;
  return best;
}

TEST(Movers, FollowsWhatMovesWithItsVelocity) {
  Scene s;
  MoverTracker tracker(s.spec.laser.beams);
  const MoverConfig cfg;
  // A person-sized disc 4 m ahead, 0.5 m left, coming at 0.4 m/s; the AGV stands.
  for (int i = 0; i < 6; ++i) {
    s.see({0, 0, 0}, 0.0, {{{4.0 - 0.04 * i, 0.5}, 0.3}});
    tracker.update(cfg, s.builder.points_x(), s.builder.points_y(), s.builder.frame_change());
  }
  const Mover* m = mover_near(tracker, {3.8 - 0.2, 0.5});
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->matched, 5);
  EXPECT_NEAR(m->velocity.x, -0.4, 0.03);
  EXPECT_NEAR(m->velocity.y, 0.0, 0.06) << "the visible side turns towards the scanner as it comes nearer: a little sideways";
  EXPECT_EQ(tracker.movers().size(), 1u) << "nothing else is in view";
}

TEST(Movers, TakesTheAgvsOwnMotionOut) {
  Scene s;
  MoverTracker tracker(s.spec.laser.beams);
  const MoverConfig cfg;
  // Driving at 0.5 m/s, turning at 0.2 rad/s, past a disc that stands.
  Pose2 pose{0, 0, 0};
  for (int i = 0; i < 8; ++i) {
    if (i > 0) pose = Pose2{pose.x + 0.05 * std::cos(pose.theta), pose.y + 0.05 * std::sin(pose.theta), pose.theta + 0.02};
    s.see(pose, 0.5, {{{4.0, 0.6}, 0.3}});
    tracker.update(cfg, s.builder.points_x(), s.builder.points_y(), s.builder.frame_change());
  }
  const Mover* m = mover_near(tracker, to_body(pose, {3.8, 0.6}));
  ASSERT_NE(m, nullptr);
  EXPECT_GE(m->matched, 6);
  EXPECT_LT(norm(m->velocity), 0.05) << "a standing disc does not move because the AGV does";
}

TEST(Movers, DropsWallsAndStartsAfreshAfterAGap) {
  Scene s;
  MoverTracker tracker(s.spec.laser.beams);
  const MoverConfig cfg;
  // A wall of posts 5 cm apart along y = 1 (one cluster 4 m long) and a disc.
  std::vector<Circle> scene{{{3.0, -0.5}, 0.3}};
  for (double x = 0.5; x < 4.5; x += 0.05) scene.push_back({{x, 1.0}, 0.03});
  s.see({0, 0, 0}, 0.0, scene);
  tracker.update(cfg, s.builder.points_x(), s.builder.points_y(), s.builder.frame_change());
  for (const Mover& m : tracker.movers()) EXPECT_LT(m.centroid.y, 0.5) << "the wall is no mover";
  ASSERT_NE(mover_near(tracker, {2.8, -0.5}), nullptr);
  s.see({0, 0, 0}, 0.0, scene);
  tracker.update(cfg, s.builder.points_x(), s.builder.points_y(), s.builder.frame_change());
  const Mover* matched = mover_near(tracker, {2.8, -0.5});
  ASSERT_NE(matched, nullptr);
  EXPECT_EQ(matched->matched, 1);
  s.stamp += s.spec.max_gap;  // a gap in time: the previous scan is not used
  s.see({0, 0, 0}, 0.0, scene);
  tracker.update(cfg, s.builder.points_x(), s.builder.points_y(), s.builder.frame_change());
  const Mover* fresh = mover_near(tracker, {2.8, -0.5});
  ASSERT_NE(fresh, nullptr);
  EXPECT_EQ(fresh->matched, 0);
}

TEST(Movers, ConfigOutOfBoundsIsNamed) {
  MoverConfig cfg;
  cfg.join = 0.0;
  EXPECT_EQ(cfg.validate().message(), "movers.join 0 is outside [0.01, 5]");
  GiveWayConfig gw;
  gw.movers.min_points = 0;
  EXPECT_EQ(gw.validate().message(), "movers.min_points 0 is outside [1, 1000]");
  gw = {};
  gw.ahead = -1.0;
  EXPECT_EQ(gw.validate().message(), "give_way.ahead -1 is outside [0.01, 10]");
}

// Whether a move along `curvature` from `pose` waits, after the AGV watched
// `scene(i)` for 0.6 s from there.
bool waits(const GiveWayConfig& cfg, const Pose2& pose, double curvature, const std::function<std::vector<Circle>(int)>& scene) {
  Scene s;
  GiveWay give_way(s.spec);
  for (int i = 0; i < 6; ++i) {
    s.see(pose, 0.0, scene(i));
    give_way.observe(cfg, s.builder);
  }
  return give_way.waits(cfg, pose, s.builder.projection(), curvature);
}

TEST(GiveWay, WaitsInItsOwnHalfForWhatComesTheOtherWayInTheOncomingOne) {
  const GiveWayConfig cfg;
  const Pose2 on_path{0, 0, 0};
  const double left = 1.0, straight = 0.0, right = -1.0;
  // An AGV-sized box seen as a disc, 4 m ahead in the left half, coming at 0.4 m/s.
  const auto oncoming = [](int i) { return std::vector<Circle>{{{4.0 - 0.04 * i, 0.5}, 0.25}}; };
  EXPECT_TRUE(waits(cfg, on_path, left, oncoming)) << "swerving left into its way";
  EXPECT_FALSE(waits(cfg, on_path, straight, oncoming)) << "staying in its own half";
  EXPECT_FALSE(waits(cfg, on_path, right, oncoming));
  EXPECT_FALSE(waits(cfg, {0, 0.3, 0}, left, oncoming)) << "already in the oncoming half: passing";
  const auto receding = [](int i) { return std::vector<Circle>{{{4.0 + 0.04 * i, 0.5}, 0.25}}; };
  EXPECT_FALSE(waits(cfg, on_path, left, receding)) << "going the same way";
  const auto slow = [](int i) { return std::vector<Circle>{{{4.0 - 0.01 * i, 0.5}, 0.25}}; };
  EXPECT_FALSE(waits(cfg, on_path, left, slow)) << "0.1 m/s: a cart creeping, not given way to";
  const auto in_own_half = [](int i) { return std::vector<Circle>{{{4.0 - 0.04 * i, -0.5}, 0.25}}; };
  EXPECT_FALSE(waits(cfg, on_path, left, in_own_half)) << "what comes in its own half is the shield's";
  const auto far = [](int i) { return std::vector<Circle>{{{7.0 - 0.04 * i, 0.5}, 0.25}}; };
  EXPECT_FALSE(waits(cfg, on_path, left, far)) << "beyond range";
  const auto crossing = [](int i) { return std::vector<Circle>{{{3.0, 0.9 - 0.1 * i}, 0.3}}; };
  EXPECT_FALSE(waits(cfg, on_path, left, crossing)) << "a person crossing comes across, not along";
  GiveWayConfig off = cfg;
  off.enabled = false;
  EXPECT_FALSE(waits(off, on_path, left, oncoming));
  // Driving on the left: mirrored.
  GiveWayConfig keep_left = cfg;
  keep_left.keep_left = true;
  const auto oncoming_right = [](int i) { return std::vector<Circle>{{{4.0 - 0.04 * i, -0.5}, 0.25}}; };
  EXPECT_TRUE(waits(keep_left, on_path, right, oncoming_right));
  EXPECT_FALSE(waits(keep_left, on_path, left, oncoming_right));
}

TEST(GiveWay, ObservingAllocatesNothing) {
  Scene s;
  GiveWay give_way(s.spec);
  const GiveWayConfig cfg;
  std::size_t allocations = 0;
  for (int i = 0; i < 6; ++i) {
    s.see({0, 0, 0}, 0.0, {{{4.0 - 0.04 * i, 0.5}, 0.25}, {{2.0, -0.6}, 0.5}});
    const std::size_t before = testing::allocations();
    give_way.observe(cfg, s.builder);
    allocations += testing::allocations() - before;
  }
  EXPECT_TRUE(give_way.waits(cfg, {0, 0, 0}, s.builder.projection(), 1.0));
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace agv
