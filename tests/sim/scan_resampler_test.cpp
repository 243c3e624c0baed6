// Scans of other sensors, mounted elsewhere, give the model the features of
// its own scanner: each sensor is simulated by ray casting the same scene,
// its scan resampled (agv/scan_resampler.hpp) and the state built from it.
#include "agv/scan_resampler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "agv/planner.hpp"
#include "agv/state_builder.hpp"
#include "sim/laser_scanner.hpp"

namespace agv {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A sensor as a ScannerInfo and the simulator's LaserConfig that measures like it.
struct Sensor {
  ScannerInfo info;
  bool upside_down = false;  // mounted flipped: its beams run clockwise (negative increment)
};

Sensor make_sensor(const std::string& name, double first_deg, double increment_deg, int beams, double range_max, Pose2 mount,
                   bool upside_down = false) {
  Sensor s;
  s.info.name = name;
  s.info.x = mount.x, s.info.y = mount.y, s.info.yaw = mount.theta;
  s.info.angle_min = first_deg * kDeg;
  s.info.angle_increment = increment_deg * kDeg;
  s.info.beams = beams;
  s.info.range_min = 0.05;
  s.info.range_max = range_max;
  s.upside_down = upside_down;
  return s;
}

struct Scene {
  GlobalPath path = *GlobalPath::create(std::vector<Vec2>{{0, 0}, {20, 0}}, 2.0);
  std::vector<Circle> circles{{{2.6, -0.45}, 0.5}, {{4.2, 0.6}, 0.5}, {{1.2, 0.85}, 0.25}};
  Pose2 pose{0.4, 0.1, 0.08};

  // What `s` measures from `pose`, in its own beam order.
  std::vector<float> measure(const Sensor& s) const {
    LaserConfig c;
    const double first = s.upside_down ? s.info.angle(s.info.beams - 1) : s.info.angle_min;
    c.angle_min = first;
    c.angle_max = first + std::abs(s.info.angle_increment) * (s.info.beams - 1);
    c.beams = s.info.beams;
    c.range_min = s.info.range_min;
    c.range_max = s.info.range_max;
    c.mount = {s.info.x, s.info.y};
    c.mount_yaw = s.info.yaw;
    std::vector<float> out(static_cast<std::size_t>(c.beams));
    sim::LaserScanner(c, 0.0).scan(pose, circles, path.edges(), nullptr, out);
    if (s.upside_down) std::reverse(out.begin(), out.end());
    return out;
  }

  std::vector<float> state(std::span<const float> model_ranges) const {
    const StateSpec spec;
    StateBuilder b(spec);
    std::vector<float> out(static_cast<std::size_t>(spec.size()));
    EXPECT_TRUE(b.build({model_ranges, pose, 0.5, &path}, out).ok());
    return out;
  }
};

std::vector<Sensor> sensors() {
  return {
      make_sensor("sick-s300 at the model's mount", -135, 0.5, 541, 30, {0.3, 0.0, 0.0}),
      make_sensor("hokuyo-utm30lx 0.4 m ahead", -135, 0.25, 1081, 30, {0.4, 0.0, 0.0}),
      make_sensor("rplidar from -pi, turned round", -180, 1.0, 360, 12, {0.2, 0.0, M_PI}),
      make_sensor("sick-s300 upside down, off-centre", 135, -0.5, 541, 30, {0.35, 0.05, 0.0}, true),
  };
}

TEST(ScanResampler, EverySensorLayoutGivesTheModelItsOwnScannersFeatures) {
  const Scene scene;
  const StateSpec spec;
  Sensor own = make_sensor("own", -120, 240.0 / 359, 360, 8, {0.3, 0.0, 0.0});
  const std::vector<float> truth = scene.state(scene.measure(own));
  for (const Sensor& s : sensors()) {
    auto r = ScanResampler::create(spec.laser, {s.info});
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    EXPECT_TRUE(r->unseen_beams().empty()) << s.info.name << " covers +-120 deg";
    const std::vector<float> ranges = scene.measure(s);
    std::vector<float> model(static_cast<std::size_t>(spec.laser.beams));
    ASSERT_TRUE(r->resample(std::vector<LaserScan>{{s.info.angle_min, s.info.angle_increment, ranges, {}}}, model).ok());
    const std::vector<float> got = scene.state(model);
    for (int k = 0; k < spec.sectors; ++k)  // sector minima / 8 m
      EXPECT_NEAR(got[k], truth[k], 0.01) << s.info.name << ", sector " << k;
    for (int k = 0; k < 2 * spec.tentacles.n; ++k)  // free lengths / zone length
      EXPECT_NEAR(got[spec.free_length_offset() + k], truth[spec.free_length_offset() + k], 0.04)
          << s.info.name << ", free length " << k;
  }
}

TEST(ScanResampler, ANarrowScannerLeavesNamedSectorsUnseenAndOccupied) {
  // A CARMEN-era SICK LMS: 180 beams of 1 deg from -90 deg.
  const Sensor lms = make_sensor("lms200", -90, 1.0, 180, 80, {0.3, 0.0, 0.0});
  const StateSpec spec;
  auto r = ScanResampler::create(spec.laser, {lms.info});
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->unseen_beams().empty());
  for (int i : r->unseen_beams()) EXPECT_GT(std::abs(spec.laser.angle(i)), 89.0 * kDeg) << "beam " << i;
  const Scene scene;
  std::vector<float> model(static_cast<std::size_t>(spec.laser.beams));
  const std::vector<float> ranges = scene.measure(lms);
  ASSERT_TRUE(r->resample(std::vector<LaserScan>{{lms.info.angle_min, lms.info.angle_increment, ranges, {}}}, model).ok());
  // (the edge beam at -90.6 deg shares half its width with the LMS's first beam)
  for (int i : r->unseen_beams()) {
    if (std::abs(spec.laser.angle(i)) > 91.0 * kDeg) {
      EXPECT_TRUE(std::isnan(model[i])) << "unknown: the blind rule reads it as occupied";
    }
  }
  auto free_rule = ScanResampler::create(spec.laser, {lms.info}, UnseenRule::free);
  ASSERT_TRUE(free_rule->resample(std::vector<LaserScan>{{lms.info.angle_min, lms.info.angle_increment, ranges, {}}}, model).ok());
  for (int i : r->unseen_beams()) EXPECT_TRUE(std::isinf(model[i]));

  // Through the Planner: the sectors beyond +-90 deg are named at create,
  // and each decision counts them blind.
  auto shipped = CompiledModel::load_file(std::string(AGV_SCENARIO_DIR) + "/../../models/agv_actor.onnx");
  ASSERT_TRUE(shipped.ok());
  PlannerConfig pc;
  pc.scanners = {lms.info};
  auto planner = Planner::create(*shipped, pc);
  ASSERT_TRUE(planner.ok()) << planner.error().to_string();
  EXPECT_EQ(planner->unseen_sectors(), (std::vector<std::string>{"sector 0 (-120..-100 deg)", "sector 1 (-100..-80 deg)",
                                                                  "sector 10 (80..100 deg)", "sector 11 (100..120 deg)"}));
  const Decision d = planner->decide(std::vector<LaserScan>{{lms.info.angle_min, lms.info.angle_increment, ranges, {}, 1.0}}, scene.pose,
                                     scene.path, 0.5, -1.0);
  EXPECT_TRUE(d.status.ok()) << d.status.to_string();
  EXPECT_EQ(d.blind_sectors, 4);
  const Decision wrong = planner->decide(std::vector<LaserScan>{}, scene.pose, scene.path, 0.5, -1.0);
  EXPECT_EQ(wrong.reason, DecisionReason::bad_input);
  EXPECT_EQ(wrong.speed, 0.0);
}

TEST(ScanResampler, FrontAndRearScannersTogetherSeeAll) {
  const StateSpec spec;
  // Two 270 deg scanners on opposite corners, as safety scanners are fitted.
  const Sensor front = make_sensor("front", -135, 0.5, 541, 30, {0.3, 0.2, M_PI / 4});
  const Sensor rear = make_sensor("rear", -135, 0.5, 541, 30, {-0.3, -0.2, -3 * M_PI / 4});
  auto alone = ScanResampler::create(spec.laser, {front.info});
  auto both = ScanResampler::create(spec.laser, {front.info, rear.info});
  ASSERT_TRUE(alone.ok() && both.ok());
  EXPECT_FALSE(alone->unseen_beams().empty());
  EXPECT_TRUE(both->unseen_beams().empty()) << "the rear one sees what lies beside and behind";
  const Scene scene;
  std::vector<float> model(static_cast<std::size_t>(spec.laser.beams));
  const std::vector<float> f = scene.measure(front), b = scene.measure(rear);
  ASSERT_TRUE(both->resample(std::vector<LaserScan>{{front.info.angle_min, front.info.angle_increment, f, {}},
                                                    {rear.info.angle_min, rear.info.angle_increment, b, {}}},
                             model)
                  .ok());
  const auto unknown = [&] { return std::count_if(model.begin(), model.end(), [](float v) { return std::isnan(v); }); };
  // What is left unknown is parallax: wall behind a near obstacle that the
  // model's mount would see and neither corner does.
  const auto with_both = unknown();
  EXPECT_LE(with_both, 18) << "5 % of the beams";
  ASSERT_TRUE(alone->resample(std::vector<LaserScan>{{front.info.angle_min, front.info.angle_increment, f, {}}}, model).ok());
  EXPECT_GE(unknown(), with_both + 40) << "the front corner alone cannot see the right side";
}

TEST(ScanResampler, AScanThatDoesNotMatchItsScannerIsRefusedByField) {
  const StateSpec spec;
  const Sensor s = make_sensor("front", -135, 0.5, 541, 30, {0.3, 0.0, 0.0});
  auto r = ScanResampler::create(spec.laser, {s.info});
  ASSERT_TRUE(r.ok());
  std::vector<float> model(static_cast<std::size_t>(spec.laser.beams)), ranges(541, 2.0f), short_scan(540, 2.0f);
  auto refused = [&](const LaserScan& m, const std::string& fragment) {
    const Status st = r->resample(std::vector<LaserScan>{m}, model);
    EXPECT_EQ(st.code(), StatusCode::invalid_argument);
    EXPECT_NE(st.message().find(fragment), std::string::npos) << st.message();
  };
  refused({s.info.angle_min, s.info.angle_increment, short_scan, {}}, "scanner 'front': ranges holds 540 beams, expected 541");
  refused({-M_PI, s.info.angle_increment, ranges, {}}, "scanner 'front': angle_min differs");
  refused({s.info.angle_min, 0.25 * kDeg, ranges, {}}, "scanner 'front': angle_increment differs");
  EXPECT_FALSE(r->resample({}, model).ok());
  ScannerInfo bad = s.info;
  bad.angle_increment = 0;
  EXPECT_FALSE(ScanResampler::create(spec.laser, {bad}).ok());
  bad = s.info;
  bad.range_max = bad.range_min;
  EXPECT_FALSE(ScanResampler::create(spec.laser, {bad}).ok());
  // One NaN beam among good ones leaves the model's beam to its neighbours' returns.
  ranges[270] = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(r->resample(std::vector<LaserScan>{{s.info.angle_min, s.info.angle_increment, ranges, {}}}, model).ok());
  EXPECT_EQ(std::count_if(model.begin(), model.end(), [](float v) { return std::isnan(v); }), 0);
}

}  // namespace
}  // namespace agv
