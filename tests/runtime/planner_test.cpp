#include "agv/planner.hpp"

#include <gtest/gtest.h>
#include <onnx/onnx_pb.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "agv/kinematics.hpp"
#include "agv/model_contract.hpp"
#include "agv/safety_shield.hpp"
#include "agv/testing/alloc_counter.hpp"
#include "export/actor_export.hpp"
#include "scans.hpp"

namespace agv {
namespace {

std::span<const std::uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// An actor that always outputs `action` (one linear layer, zero weights).
exporter::ActorExport constant_actor(const PlannerConfig& cfg, std::vector<float> action) {
  exporter::ActorExport a;
  a.spec = cfg.spec;
  a.action = cfg.action;
  exporter::DenseLayer L;
  L.weight = Eigen::MatrixXf::Zero(cfg.action.size(), cfg.spec.size());
  L.bias = Eigen::Map<Eigen::VectorXf>(action.data(), static_cast<Eigen::Index>(action.size()));
  L.activation = exporter::Activation::none;
  a.layers = {L};
  return a;
}

std::shared_ptr<const CompiledModel> compile(const exporter::ActorExport& a) {
  auto bytes = exporter::export_actor(a);
  EXPECT_TRUE(bytes.ok()) << bytes.status().to_string();
  auto m = CompiledModel::load_bytes(as_bytes(*bytes));
  EXPECT_TRUE(m.ok()) << m.status().to_string();
  return *m;
}

std::vector<float> straight_ahead(const PlannerConfig& cfg, int k = -1) {
  std::vector<float> out(cfg.action.size());
  const TentacleFamily fam{0.5 * (cfg.action.r_min_lo + cfg.action.r_min_hi), 0.5 * (cfg.action.rho_lo + cfg.action.rho_hi),
                           cfg.action.n_choices.front()};
  encode_action(fam, k < 0 ? fam.middle() : k, false, cfg.action, out);
  return out;
}

GlobalPath straight_path() {
  const std::vector<Vec2> pts{{0, 0}, {20, 0}};
  return *GlobalPath::create(pts, 2.0);
}

// Ranges of the default laser at `pose` seeing only the given circles.
std::vector<float> scan_of(const PlannerConfig& cfg, const Pose2& pose, const std::vector<Circle>& circles) {
  return testing::scan_of(cfg.spec.laser, pose, circles);
}

TEST(Planner, DrivesTheActorsChoiceWhenClear) {
  const PlannerConfig cfg;
  auto planner = Planner::create(compile(constant_actor(cfg, straight_ahead(cfg, 5))), cfg);
  ASSERT_TRUE(planner.ok()) << planner.status().to_string();
  const GlobalPath path = straight_path();
  const auto scan = scan_of(cfg, {2, 0, 0}, {});
  const Decision d = planner->decide(scan, {2, 0, 0}, path, 0.5, -1);
  ASSERT_TRUE(d.status.ok()) << d.status.to_string();
  EXPECT_EQ(d.tentacle, 5);
  EXPECT_FALSE(d.shield_intervened);
  EXPECT_FALSE(d.stop);
  EXPECT_DOUBLE_EQ(d.speed, cfg.action.speed);
  EXPECT_NEAR(d.curvature, d.action.family.curvature(5), 1e-12);
  EXPECT_GT(d.curvature, 0.0);  // k < middle is a left turn
  EXPECT_GT(d.timings.total_us, 0.0);
}

TEST(Planner, ShieldSwervesToTheNearestClearTentacle) {
  const PlannerConfig cfg;
  auto planner = Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg);
  ASSERT_TRUE(planner.ok());
  const GlobalPath path = straight_path();
  // A thin post 0.64 m ahead of o, 0.2 m left: straight
  // is blocked within the braking distance (0.7 m at 0.5 m/s).
  const Pose2 pose{2, 0, 0};
  ASSERT_NEAR(cfg.shield.braking_distance(0.5), 0.7, 1e-12);
  const auto scan = scan_of(cfg, pose, {{{2.69, 0.2}, 0.05}});  // a thin post
  const Decision d = planner->decide(scan, pose, path, 0.5, -1);
  ASSERT_TRUE(d.status.ok());
  EXPECT_EQ(d.action.k, d.action.family.middle());
  EXPECT_TRUE(d.shield_intervened);
  EXPECT_FALSE(d.stop);
  EXPECT_NE(d.tentacle, d.action.k);
  // What it took is clear, and nothing nearer in curvature is.
  const StateBuilder& b = planner->state_builder();
  EXPECT_EQ(b.free_lengths_for(d.curvature).collision, cfg.spec.zones.collision.length);
  for (int k = 0; k < d.action.family.n; ++k) {
    const double kappa = d.action.family.curvature(k);
    if (std::abs(kappa) < std::abs(d.curvature) - 1e-12) {
      EXPECT_LT(b.free_lengths_for(kappa).collision, cfg.spec.zones.collision.length) << k;
    }
  }
  EXPECT_LT(d.curvature, 0.0);  // the obstacle is left of centre: swerve right
}

// The shield's choice, by its definition: of the family, the tentacle nearest
// the chosen one in curvature (the lower k on a tie) whose D_s is clear along
// its whole length, else the nearest clear for the braking distance, else the
// nearest (the chosen one too) clear for the braking distance of a speed no
// lower than slow_min_speed, at the highest such speed; else the nearest on
// which the body's own sweep, creep_margin to spare, has room to creep; else stop.
ShieldResult shield_by_definition(const ShieldConfig& cfg, const StateBuilder& b, const Action& a) {
  ShieldResult r{false, false, a.k, a.curvature, a.speed, {}};
  const double length = b.spec().zones.collision.length, needed = std::min(cfg.braking_distance(a.speed), length);
  // D_s, and the band of the body's sweep (its front's outer corner on the
  // circle of radius hypot(R + W_r/2, body_front)) with sweep_margin, where wider.
  const auto free = [&](double curvature) {
    double f = b.free_lengths_for(curvature).collision;
    if (curvature == 0.0) return f;
    const double r = 1.0 / std::abs(curvature);
    const double width = 2.0 * (std::hypot(r + 0.5 * cfg.body_width, cfg.body_front) - r + cfg.sweep_margin);
    if (width > b.spec().zones.collision.width) f = std::min(f, b.free_length_for(curvature, Band{width, length}));
    return f;
  };
  if (free(a.curvature) >= needed) return r;
  r.intervened = true;
  for (const double threshold : {length, needed}) {
    int best = -1;
    double best_gap = std::numeric_limits<double>::infinity();
    for (int k = 0; k < a.family.n; ++k) {
      const double gap = std::abs(a.family.curvature(k) - a.curvature);
      if (free(a.family.curvature(k)) >= threshold && gap < best_gap) best = k, best_gap = gap;
    }
    if (best >= 0) {
      r.k = best, r.curvature = a.family.curvature(best);
      return r;
    }
  }
  int best = -1;
  double best_gap = std::numeric_limits<double>::infinity(), best_speed = 0.0;
  for (int k = 0; k < a.family.n && cfg.slow_down; ++k) {
    const double gap = std::abs(a.family.curvature(k) - a.curvature);
    const double v = std::min(a.speed, cfg.speed_for(free(a.family.curvature(k))));
    if (v >= cfg.slow_min_speed && gap < best_gap) best = k, best_gap = gap, best_speed = v;
  }
  if (best >= 0) {
    r.k = best, r.curvature = a.family.curvature(best), r.speed = best_speed;
    return r;
  }
  // Creeping: the band of the body's sweep with creep_margin each side,
  // clear for the braking distance at creep_speed.
  for (int k = 0; k < a.family.n && cfg.creep; ++k) {
    const double c = a.family.curvature(k), gap = std::abs(c - a.curvature);
    const double r_arc = 1.0 / std::abs(c);
    const double half = (c == 0.0 ? 0.5 * cfg.body_width : std::hypot(r_arc + 0.5 * cfg.body_width, cfg.body_front) - r_arc) + cfg.creep_margin;
    if (b.free_length_for(c, Band{2.0 * half, length}) >= cfg.braking_distance(cfg.creep_speed) && gap < best_gap) best = k, best_gap = gap;
  }
  if (best >= 0) {
    r.k = best, r.curvature = a.family.curvature(best), r.speed = std::min(a.speed, cfg.creep_speed);
    return r;
  }
  r.speed = 0.0;
  return r;
}

TEST(Planner, TheShieldTakesWhatItsDefinitionTakes) {
  PlannerConfig cfg;
  cfg.shield.motion_aware = false;  // the free-length rule only
  const GlobalPath path = straight_path();
  StateBuilder builder(cfg.spec);
  builder.prepare(path);
  std::vector<float> state(cfg.spec.size());
  std::mt19937 gen(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int swerved = 0, stopped = 0, short_swerves = 0, slowed = 0, crept = 0;
  for (int q = 0; q < 600; ++q) {
    const Pose2 pose{2, 0.6 * (u(gen) - 0.5), 0.6 * (u(gen) - 0.5)};
    std::vector<Circle> circles;
    for (int i = 0; i < 1 + q % 4; ++i) circles.push_back({{2.4 + 1.2 * u(gen), 1.6 * (u(gen) - 0.5)}, 0.05 + 0.25 * u(gen)});
    if (q % 3 == 0) {  // a row of posts across the aisle beyond the braking distance: nothing is clear all along D_s
      const double x = 2.9 + 0.5 * u(gen);
      for (double y = -1.2; y <= 1.2; y += 0.25) circles.push_back({{x, y}, 0.1});
    }
    if (q % 5 == 1) {  // two posts just ahead of the front face, about as far apart as the body is wide: creep or stop
      const BodyFrame body(pose);
      const double x = 0.31 + 0.06 * u(gen), left = 0.215 + 0.045 * u(gen), right = 0.215 + 0.045 * u(gen);
      circles = {{body.world({x, left + 0.01}), 0.01}, {body.world({x, -right - 0.01}), 0.01}};
    }
    ASSERT_TRUE(builder.build({scan_of(cfg, pose, circles), pose, 0.5, &path}, state).ok());
    const TentacleFamily fam{cfg.action.r_min_lo + u(gen) * (cfg.action.r_min_hi - cfg.action.r_min_lo),
                             cfg.action.rho_lo + u(gen) * (cfg.action.rho_hi - cfg.action.rho_lo), cfg.action.n_choices.front()};
    Action a{fam, static_cast<int>(u(gen) * fam.n) % fam.n, false, 0.0, 0.5};
    a.curvature = fam.curvature(a.k);
    const ShieldResult got = apply_shield(cfg.shield, builder, a), want = shield_by_definition(cfg.shield, builder, a);
    ASSERT_EQ(got.intervened, want.intervened) << q;
    ASSERT_EQ(got.k, want.k) << q;
    ASSERT_EQ(got.speed, want.speed) << q;
    ASSERT_EQ(got.curvature, want.curvature) << q;
    swerved += got.intervened && got.speed > 0.0, stopped += got.speed == 0.0, slowed += got.speed > 0.0 && got.speed < a.speed;
    crept += got.speed == cfg.shield.creep_speed && cfg.shield.speed_for(builder.free_lengths_for(got.curvature).collision) < cfg.shield.slow_min_speed;
    short_swerves += got.intervened && got.speed > 0.0 && builder.free_lengths_for(got.curvature).collision < cfg.spec.zones.collision.length;
  }

  EXPECT_GT(swerved, 40) << "the scenes make the shield swerve";
  EXPECT_GT(short_swerves, 20) << "also where only the braking distance is clear";
  EXPECT_GT(slowed, 20) << "slow down";
  EXPECT_GT(crept, 10) << "creep where only the body's own room is clear";
  EXPECT_GT(stopped, 20) << "and stop";
}

// On the tightest tentacle (R_min 0.5 m) the body's front corner sweeps
// 0.262 m from the arc, beyond D_s's 0.25 m: a post just outside D_s there
// shortens the free length the shield goes by; one beyond the sweep does not.
TEST(Planner, TheShieldCountsTheBodysSweepOnTightArcs) {
  const PlannerConfig cfg;
  const GlobalPath path = straight_path();
  const Pose2 pose{2, 0, 0};
  const double k = -2.0;  // right, about C = (0, -0.5) in the body frame
  // D_s's and the shield's free lengths, with a post `radius` from C (none: 0).
  auto free_with_post_at = [&](double radius) {
    StateBuilder builder(cfg.spec);
    builder.prepare(path);
    std::vector<float> state(cfg.spec.size());
    const double a = 40.0 * M_PI / 180.0;  // round the arc from o
    std::vector<Circle> posts;
    if (radius > 0.0) posts.push_back({{2.0 + radius * std::sin(a), -0.5 + radius * std::cos(a)}, 0.005});
    EXPECT_TRUE(builder.build({scan_of(cfg, pose, posts), pose, 0.5, &path}, state).ok());
    return std::pair{builder.free_lengths_for(k).collision, swept_free_length(cfg.shield, builder, k)};
  };
  const auto [ds_none, swept_none] = free_with_post_at(0.0);  // the aisle's edge ends both
  const auto [ds_between, swept_between] = free_with_post_at(0.765);  // D_s reaches 0.75 from C, the corner 0.762 + 0.01
  EXPECT_DOUBLE_EQ(ds_between, ds_none) << "outside D_s";
  EXPECT_LT(swept_between, swept_none - 0.3) << "inside the sweep";
  const auto [ds_beyond, swept_beyond] = free_with_post_at(0.79);
  EXPECT_DOUBLE_EQ(swept_beyond, swept_none) << "beyond the sweep and its margin";
}

TEST(Planner, ShieldStopsWhenNothingIsClear) {
  const PlannerConfig cfg;
  auto planner = Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg);
  const GlobalPath path = straight_path();
  const Pose2 pose{2, 0, 0};
  const auto scan = scan_of(cfg, pose, {{{2.65, 0.0}, 0.3}});  // touching the body's front: not even a creep stops in time
  const Decision d = planner->decide(scan, pose, path, 0.5, -1);
  EXPECT_TRUE(d.shield_intervened);
  EXPECT_TRUE(d.stop);
  EXPECT_EQ(d.speed, 0.0);
}

// Where only a slower speed stops in time, the shield slows down to it
// (Nav2's collision monitor's slowdown); switched off, it stops there.
TEST(Planner, ShieldSlowsDownWhereOnlyASlowerSpeedStopsInTime) {
  PlannerConfig cfg;
  const GlobalPath path = straight_path();
  const Pose2 pose{2, 0, 0};
  const auto scan = scan_of(cfg, pose, {{{2.75, 0.0}, 0.3}});  // 0.15 m in front of the body
  auto planner = Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg);
  const Decision d = planner->decide(scan, pose, path, 0.5, -1);
  ASSERT_TRUE(d.status.ok());
  EXPECT_TRUE(d.shield_intervened);
  EXPECT_EQ(d.reason, DecisionReason::driving);
  EXPECT_GE(d.speed, cfg.shield.slow_min_speed);
  EXPECT_LT(d.speed, 0.5);
  EXPECT_LE(cfg.shield.braking_distance(d.speed), planner->state_builder().free_lengths_for(d.curvature).collision + 1e-9)
      << "it stops in time at the speed it took";
  EXPECT_NEAR(cfg.shield.braking_distance(cfg.shield.speed_for(0.6)), 0.6, 1e-12) << "speed_for inverts braking_distance";
  cfg.shield.slow_down = false;
  cfg.shield.creep = false;
  auto strict = Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg);
  EXPECT_EQ(strict->decide(scan, pose, path, 0.5, -1).reason, DecisionReason::shield_stop);
}

// Between two posts closer together than D_s is wide (0.5 m) but wider
// apart than the body (0.4 m) with creep_margin to spare each side, just
// ahead: neither full speed nor slow_min_speed stops in time on D_s, so the
// shield creeps on at creep_speed; with less room than the margin, or with
// creep off, it stops.
TEST(Planner, TheShieldCreepsThroughAGapTheBodyFits) {
  PlannerConfig cfg;
  const GlobalPath path = straight_path();
  const Pose2 pose{2, 0, 0};
  const auto decide_between = [&](const PlannerConfig& c, double y) {  // posts of radius 0.01 at x = 2.31 (the front face 2.3), y = +-y
    auto planner = Planner::create(compile(constant_actor(c, straight_ahead(c))), c);
    return planner->decide(scan_of(c, pose, {{{2.31, y}, 0.01}, {{2.31, -y}, 0.01}}), pose, path, 0.5, -1);
  };
  const double room = 0.5 * cfg.shield.body_width + cfg.shield.creep_margin;  // 0.22 m from the centre line
  const Decision fits = decide_between(cfg, room + 0.01 + 0.015);
  EXPECT_EQ(fits.reason, DecisionReason::driving);
  EXPECT_TRUE(fits.shield_intervened);
  EXPECT_DOUBLE_EQ(fits.speed, cfg.shield.creep_speed);
  EXPECT_LT(fits.tentacle, cfg.action.n_choices.front()) << "a tentacle of the family";
  const Decision wide = decide_between(cfg, 0.5 * cfg.spec.zones.collision.width + 0.01 + 0.01);
  EXPECT_FALSE(wide.shield_intervened) << "D_s itself clear: nothing for the shield to do";
  EXPECT_DOUBLE_EQ(wide.speed, 0.5);
  EXPECT_EQ(decide_between(cfg, room + 0.01 - 0.015).reason, DecisionReason::shield_stop) << "the body's margin is not there";
  PlannerConfig off = cfg;
  off.shield.creep = false;
  EXPECT_EQ(decide_between(off, room + 0.01 + 0.015).reason, DecisionReason::shield_stop);
}

TEST(Planner, NanScanIsUnknownAndStopsNeverPropagates) {
  const PlannerConfig cfg;
  auto planner = Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg);
  const GlobalPath path = straight_path();
  std::vector<float> scan(cfg.spec.laser.beams, std::numeric_limits<float>::quiet_NaN());
  const Decision d = planner->decide(scan, {2, 0, 0}, path, 0.5, -1);
  ASSERT_TRUE(d.status.ok());
  EXPECT_TRUE(d.stop);
  EXPECT_EQ(d.blind_sectors, cfg.spec.sectors) << "the decision says why";
  for (float v : planner->last_state()) EXPECT_TRUE(std::isfinite(v));
  EXPECT_TRUE(std::isfinite(d.curvature));
  // One NaN beam straight ahead: dropped, the AGV drives on.
  std::vector<float> one_bad = scan_of(cfg, {2, 0, 0}, {});
  one_bad[one_bad.size() / 2] = std::numeric_limits<float>::quiet_NaN();
  const Decision on = planner->decide(one_bad, {2, 0, 0}, path, 0.5, -1);
  EXPECT_FALSE(on.stop);
  EXPECT_EQ(on.blind_sectors, 0);
}

TEST(Planner, BadInputIsAStopWithAReason) {
  const PlannerConfig cfg;
  auto planner = Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg);
  const GlobalPath path = straight_path();
  std::vector<float> short_scan(10, 1.0f);
  const Decision d = planner->decide(short_scan, {2, 0, 0}, path);
  EXPECT_FALSE(d.status.ok());
  EXPECT_TRUE(d.stop);
  EXPECT_EQ(d.speed, 0.0);
  const auto scan = scan_of(cfg, {2, 0, 0}, {});
  EXPECT_FALSE(planner->decide(scan, {NAN, 0, 0}, path).status.ok());
}

TEST(Planner, DecideAllocatesNothing) {
  const PlannerConfig cfg;
  auto planner = Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg);
  const GlobalPath path = straight_path();
  planner->prepare(path);
  const Pose2 pose{2, 0, 0};
  const auto scan = scan_of(cfg, pose, {{{2.8, 0.1}, 0.15}});  // the shield works too
  (void)planner->decide(scan, pose, path);
  const std::size_t before = testing::allocations();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 200; ++i) (void)planner->decide(scan, {2.0 + 0.001 * i, 0.01, 0.0}, path);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(testing::allocations() - before, 0u);
}

// --- refusing models ------------------------------------------------------------

std::shared_ptr<const CompiledModel> with_metadata(const exporter::ActorExport& a, const std::string& key, const std::string& value) {
  onnx::ModelProto p;
  EXPECT_TRUE(p.ParseFromString(*exporter::export_actor(a)));
  for (auto& m : *p.mutable_metadata_props())
    if (m.key() == key) m.set_value(value);
  std::string bytes;
  p.SerializeToString(&bytes);
  return *CompiledModel::load_bytes(as_bytes(bytes));
}

TEST(Planner, RefusesModelsThatDoNotMatch) {
  const PlannerConfig cfg;
  const auto a = constant_actor(cfg, straight_ahead(cfg));
  auto wrong_hash = Planner::create(with_metadata(a, metadata_keys::state_spec_hash, "0x0000000000000001"), cfg);
  EXPECT_EQ(wrong_hash.status().code(), StatusCode::mismatch);
  EXPECT_NE(wrong_hash.status().message().find("agv.state_spec_hash"), std::string::npos);
  auto wrong_fan = Planner::create(with_metadata(a, metadata_keys::tentacles, "r_min=0.5;rho=1.6;n=9"), cfg);
  EXPECT_EQ(wrong_fan.status().code(), StatusCode::mismatch);
  auto wrong_golden = Planner::create(with_metadata(a, metadata_keys::golden_logits, "0.5,0.5,0.5,0.5"), cfg);
  EXPECT_EQ(wrong_golden.status().code(), StatusCode::mismatch);
  EXPECT_NE(wrong_golden.status().message().find("golden"), std::string::npos);
  // Another vehicle configuration: a different spec.
  PlannerConfig other = cfg;
  other.spec.sectors = 16;
  EXPECT_FALSE(Planner::create(compile(a), other).ok());
  // Of the same size: the refusal names the fields that differ (from the spec text the model carries).
  PlannerConfig longer = cfg;
  longer.spec.laser.range_max = 10.0;
  longer.spec.laser.mount.x = 0.4;
  auto named = Planner::create(compile(a), longer);
  ASSERT_FALSE(named.ok());
  EXPECT_NE(named.status().message().find(": laser.range_max 8 (vehicle 10), laser.mount_x 0.3 (vehicle 0.4)"), std::string::npos)
      << named.status().message();
  // A plain MLP without the contract.
  exporter::MlpModel plain;
  plain.layers = a.layers;
  auto bare = CompiledModel::load_bytes(as_bytes(*exporter::mlp_to_onnx(plain)));
  auto refused = Planner::create(*bare, cfg);
  EXPECT_EQ(refused.status().code(), StatusCode::invalid_argument);
  EXPECT_NE(refused.status().message().find("lacks"), std::string::npos);
  EXPECT_FALSE(Planner::create(nullptr, cfg).ok());
}

// --- state v2 and the motion-aware shield ---------------------------------------

TEST(Planner, TakesTheStateVersionOfTheModel) {
  PlannerConfig v2;
  v2.spec = v2.spec.with_version(2);
  const auto model = compile(constant_actor(v2, straight_ahead(v2)));
  auto planner = Planner::create(model, PlannerConfig{});  // a vehicle configured with the defaults (v1)
  ASSERT_TRUE(planner.ok()) << planner.status().to_string();
  EXPECT_EQ(planner->config().spec.version, 2);
  EXPECT_EQ(planner->last_state().size(), static_cast<std::size_t>(v2.spec.size()));
  const GlobalPath path = straight_path();
  const Decision d = planner->decide(scan_of(v2, {1, 0, 0}, {}), {1, 0, 0}, path, 0.5, -1.0, 0.0);
  EXPECT_TRUE(d.status.ok());
  EXPECT_GT(d.speed, 0.0);
}

// A person walking at the AGV is waited for, whatever the policy chose; a box
// standing at the same distance is not.
TEST(Planner, TheShieldStopsForSomethingClosingInNotForSomethingStanding) {
  PlannerConfig cfg;
  const GlobalPath path = straight_path();
  auto run = [&](bool person) {
    auto planner = std::move(Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg)).value();
    Decision d;
    for (int i = 0; i < 3; ++i) {
      const Pose2 pose{1.0 + 0.05 * i, 0, 0};
      const double x = person ? 3.2 - 1.1 * 0.1 * i : 3.2;  // walking at 1.1 m/s towards the AGV
      d = planner.decide(scan_of(cfg, pose, {Circle{{x, 0.0}, 0.3}}), pose, path, 0.5, -1.0, 0.1 * i);
    }
    return d;
  };
  const Decision walking = run(true), standing = run(false);
  EXPECT_TRUE(walking.shield_intervened);
  EXPECT_EQ(walking.speed, 0.0);
  EXPECT_FALSE(standing.shield_intervened);
  EXPECT_GT(standing.speed, 0.0);
}

// Beside the heading only what closes faster than an AGV drives stops it: a
// person walking at the AGV's flank from behind a wall, not something as slow
// as an AGV; with side_half_angle at ttc_half_angle the flank is not watched.
TEST(Planner, TheShieldStopsForAPersonAtItsFlankNotForSomethingAsSlowAsAnAgv) {
  PlannerConfig cfg;
  const GlobalPath path = straight_path();
  auto run = [&](const PlannerConfig& c, double walking_speed) {
    auto planner = std::move(Planner::create(compile(constant_actor(c, straight_ahead(c))), c)).value();
    Decision d;
    for (int i = 0; i < 3; ++i) {
      const Pose2 pose{1.0 + 0.05 * i, 0, 0};
      // 0.6 m ahead of o and 1.1 m to the left (about 60 degrees), walking across the aisle at it.
      const Circle person{{1.6 + 0.05 * i, 1.1 - walking_speed * 0.1 * i}, 0.3};
      d = planner.decide(scan_of(c, pose, {person}), pose, path, 0.5, -1.0, 0.1 * i);
    }
    return d;
  };
  const Decision person = run(cfg, 1.1);
  EXPECT_TRUE(person.shield_intervened);
  EXPECT_EQ(person.speed, 0.0) << "a person walking at its flank at 1.1 m/s";
  const Decision slow = run(cfg, 0.5);
  EXPECT_FALSE(slow.shield_intervened) << "closing at about 0.5 m/s, as an AGV drives";
  EXPECT_GT(slow.speed, 0.0);
  PlannerConfig ahead_only = cfg;
  ahead_only.shield.side_half_angle = ahead_only.shield.ttc_half_angle;
  EXPECT_GT(run(ahead_only, 1.1).speed, 0.0) << "the flank unwatched";
}

// Abeam too: a person walking at the AGV's side stops it; an AGV passing
// close beside it in the other direction, in front of the wall, does not,
// though the sector's nearest return jumps nearer as it steps in, fast
// enough for a stop (what the flank watch goes by is the return's own
// approach, StateBuilder::sector_approach, not the sector's reading).
TEST(Planner, TheShieldStopsForAPersonAbeamNotForAnAgvPassingInFrontOfTheWall) {
  PlannerConfig cfg;
  const ShieldConfig& sh = cfg.shield;
  const GlobalPath path = straight_path();
  const Circle wall{{0.0, 21.0}, 20.0};  // a wall 1 m to the left, as the laser sees it
  struct Run {
    bool stopped = false;          // any decision
    bool sector_would_stop = false;  // by the sectors' closing speeds at the flank
  };
  auto run = [&](auto other_at, int steps) {
    auto planner = std::move(Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg)).value();
    Run r;
    for (int i = 0; i < steps; ++i) {
      const Pose2 pose{1.0 + 0.05 * i, 0, 0};
      const Decision d = planner.decide(scan_of(cfg, pose, {wall, other_at(pose, i)}), pose, path, 0.5, -1.0, 0.1 * i);
      r.stopped = r.stopped || d.speed == 0.0;
      const StateBuilder& b = planner.state_builder();
      for (int k = 0; k < cfg.spec.sectors; ++k) {
        const double a = std::abs(b.sector_angle(k)), c = b.sector_closing()[k];
        if (a > sh.ttc_half_angle && a <= sh.side_half_angle && c >= sh.side_min_closing &&
            (b.sector_range()[k] - sh.body_front) / (c + 0.5 * std::cos(a)) < sh.time_to_contact)
          r.sector_would_stop = true;
      }
    }
    return r;
  };
  const double scanner_x = cfg.spec.laser.mount.x;
  // Walking across the aisle at 1.1 m/s, straight at the scanner's side.
  EXPECT_TRUE(run([&](const Pose2& p, int i) { return Circle{{p.x + scanner_x, 1.2 - 1.1 * 0.1 * i}, 0.25}; }, 4).stopped)
      << "a person walking at its side abeam";
  // Coming the other way at 0.5 m/s, 0.55 m to the left, from ahead of the scanner to abeam of it.
  const Run passing = run([&](const Pose2& p, int i) { return Circle{{p.x + scanner_x + 0.6 - 0.1 * i, 0.55}, 0.2}; }, 7);
  EXPECT_TRUE(passing.sector_would_stop) << "the sector's reading jumps as it steps in front of the wall";
  EXPECT_FALSE(passing.stopped) << "but it passes";
}

// Every decision says why it drives or stops; at the end of its path the AGV
// stops (it used to drive on), and far from its path too.
TEST(Planner, DecisionsSayWhyTheyDriveOrStop) {
  PlannerConfig cfg;
  const GlobalPath path = straight_path();  // 20 m
  auto drive = [&](const std::vector<float>& action, Pose2 pose, std::vector<Circle> circles = {}) {
    auto planner = std::move(Planner::create(compile(constant_actor(cfg, action)), cfg)).value();
    return planner.decide(scan_of(cfg, pose, circles), pose, path, 0.5, -1.0, 0.0);
  };
  const auto ahead = straight_ahead(cfg);
  EXPECT_EQ(drive(ahead, {2, 0, 0}).reason, DecisionReason::driving);
  const Decision at_end = drive(ahead, {20.2, 0, 0});
  EXPECT_EQ(at_end.reason, DecisionReason::arrived);
  EXPECT_EQ(at_end.speed, 0.0);
  EXPECT_EQ(drive(ahead, {19.0, 0, 0}).reason, DecisionReason::driving);
  const Decision far = drive(ahead, {5, 10, 0});
  EXPECT_EQ(far.reason, DecisionReason::off_path);
  EXPECT_EQ(far.speed, 0.0);
  std::vector<float> stop = ahead;
  stop.back() = 1.0f;  // the stop output above its threshold
  EXPECT_EQ(drive(stop, {2, 0, 0}).reason, DecisionReason::policy_stop);
  // A wall of obstacles across the aisle just ahead: nothing is safe.
  const Decision blocked = drive(ahead, {2, 0, 0}, {Circle{{2.55, -0.6}, 0.3}, Circle{{2.55, 0.0}, 0.3}, Circle{{2.55, 0.6}, 0.3}});
  EXPECT_EQ(blocked.reason, DecisionReason::shield_stop);
  auto planner = std::move(Planner::create(compile(constant_actor(cfg, ahead)), cfg)).value();
  const std::vector<float> short_scan(3, 1.0f);
  EXPECT_EQ(planner.decide(short_scan, {2, 0, 0}, path).reason, DecisionReason::bad_input);
  EXPECT_STREQ(to_string(DecisionReason::arrived), "arrived");
}

// A tuning value out of its bounds (a typo, a unit slip) is refused by
// create, by name: a back-up speed of 0 would back up for ever, a memory
// period of 0 would allocate without bound. The defaults pass.
TEST(Planner, RefusesTuningValuesOutOfBoundsByName) {
  const auto refusal = [](const std::function<void(PlannerConfig&)>& change) {
    PlannerConfig cfg;
    change(cfg);
    auto planner = Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg);
    return planner.ok() ? std::string("accepted") : planner.status().message();
  };
  EXPECT_EQ(refusal([](PlannerConfig&) {}), "accepted");
  EXPECT_EQ(refusal([](PlannerConfig& c) { c.back_up.escape_speed = 0.0; }), "back_up.escape_speed 0 is outside [0.01, 2]");
  EXPECT_EQ(refusal([](PlannerConfig& c) { c.back_up.speed = std::nan(""); }), "back_up.speed nan is outside [0.01, 2]");
  EXPECT_EQ(refusal([](PlannerConfig& c) { c.back_up.min_distance = 0.8; }), "back_up.min_distance 0.8 is outside [0.01, 0.5]");
  EXPECT_EQ(refusal([](PlannerConfig& c) { c.back_up.memory.period = 0.0; }), "back_up.memory.period 0 is outside [0.01, 60]");
  EXPECT_EQ(refusal([](PlannerConfig& c) { c.back_up.memory.keep_for = 600.0, c.back_up.memory.period = 0.1; }),
            "back_up.memory.keep_for / period (remembered scans) 6000 is outside [0, 4096]");
  EXPECT_EQ(refusal([](PlannerConfig& c) { c.shield.creep_speed = -0.1; }), "shield.creep_speed -0.1 is outside [0.01, 1]");
  EXPECT_EQ(refusal([](PlannerConfig& c) { c.shield.side_half_angle = 0.5; }), "shield.side_half_angle 0.5 is outside [0.7, 3.14159265]");
  EXPECT_EQ(refusal([](PlannerConfig& c) { c.recovery.speed = 5.0; }), "recovery.speed 5 is outside [0.01, 2]");
  EXPECT_EQ(refusal([](PlannerConfig& c) { c.recovery.no_progress_after = 0.0; }), "recovery.no_progress_after 0 is outside [0.1, 3600]");
  EXPECT_EQ(refusal([](PlannerConfig& c) { c.max_off_path = 0.0; }), "max_off_path 0 is outside [0.01, 1000]");
}

// A policy that stands for good with its way clear is overruled after
// recovery.stuck_after seconds, on a clear tentacle, for drive_time; never
// with nothing clear, never towards something closing in, never when off.
TEST(Planner, RecoveryDrivesOnWhenThePolicyStandsWithAClearWay) {
  PlannerConfig cfg;
  cfg.recovery.check_progress = false;  // the vehicle here does not move: its poses do not follow the commands
  const GlobalPath path = straight_path();
  std::vector<float> stop = straight_ahead(cfg);
  stop.back() = 1.0f;
  // Decisions every 0.1 s for `seconds`, the scene at step i from `scene(i)`.
  auto run = [&](const PlannerConfig& c, const std::function<std::vector<Circle>(int)>& scene, double seconds) {
    auto planner = std::move(Planner::create(compile(constant_actor(c, stop)), c)).value();
    std::vector<Decision> out;
    const Pose2 pose{2, 0, 0};  // a vehicle that does not move (the scene is what matters)
    for (int i = 0; 0.1 * i <= seconds + 1e-9; ++i)
      out.push_back(planner.decide(scan_of(c, pose, scene(i)), pose, path, 0.0, -1.0, 100.0 + 0.1 * i));
    return out;
  };
  const auto empty = [](int) { return std::vector<Circle>{}; };
  const std::vector<Decision> clear = run(cfg, empty, 6.5);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(clear[i].reason, DecisionReason::policy_stop) << i;
  for (int i = 20; i < 40; ++i) {
    EXPECT_EQ(clear[i].reason, DecisionReason::recovery) << i;
    EXPECT_DOUBLE_EQ(clear[i].speed, cfg.recovery.speed);
    EXPECT_EQ(clear[i].tentacle, 7) << "straight on, towards p_target";
  }
  EXPECT_EQ(clear[41].reason, DecisionReason::policy_stop) << "the policy's turn again";
  EXPECT_EQ(clear[61].reason, DecisionReason::recovery) << "and recovery after another stuck_after";
  // Off: the policy's stop stands.
  PlannerConfig off = cfg;
  off.recovery.enabled = false;
  for (const Decision& d : run(off, empty, 3.0)) EXPECT_EQ(d.reason, DecisionReason::policy_stop);
  // A wall of obstacles across the aisle just ahead: nothing is clear, no
  // recovery move (it stands, or backs out of the dead end: agv/back_up.hpp).
  const auto wall = [](int) { return std::vector<Circle>{{{2.55, -0.6}, 0.3}, {{2.55, 0.0}, 0.3}, {{2.55, 0.6}, 0.3}}; };
  for (const Decision& d : run(cfg, wall, 3.0)) EXPECT_LE(d.speed, 0.0);
  // A person walking at the AGV at 1.1 m/s, 2.2 m off when recovery would
  // start: waited for, not driven at.
  const auto person = [](int i) { return std::vector<Circle>{{{6.0 - 0.11 * i, 0.0}, 0.3}}; };
  for (const Decision& d : run(cfg, person, 2.5)) EXPECT_NE(d.reason, DecisionReason::recovery);
}

// A swerve into the oncoming half waits while an AGV comes the other way
// there (agv/give_way.hpp); it drives where nothing comes, or with give_way off.
TEST(Planner, GivesWayToWhatComesTheOtherWayInTheOncomingHalf) {
  PlannerConfig cfg;
  const GlobalPath path = straight_path();
  const std::vector<float> swerve_left = straight_ahead(cfg, 1);  // a tentacle curving left, into the oncoming half within 1 m
  auto last_decision = [&](const PlannerConfig& c, double lateral) {
    auto planner = std::move(Planner::create(compile(constant_actor(c, swerve_left)), c)).value();
    Decision d;
    for (int i = 0; i < 6; ++i) {
      const Pose2 pose{2, 0, 0};
      d = planner.decide(scan_of(c, pose, {{{6.0 - 0.04 * i, lateral}, 0.25}}), pose, path, 0.0, -1.0, 100.0 + 0.1 * i);
    }
    return d;
  };
  const Decision waiting = last_decision(cfg, 0.5);
  EXPECT_EQ(waiting.reason, DecisionReason::giving_way);
  EXPECT_EQ(waiting.speed, 0.0);
  EXPECT_TRUE(waiting.stop);
  EXPECT_EQ(last_decision(cfg, -0.6).reason, DecisionReason::driving) << "it comes in the AGV's own half: the shield's";
  PlannerConfig off = cfg;
  off.give_way.enabled = false;
  EXPECT_EQ(last_decision(off, 0.5).reason, DecisionReason::driving);
}

// Standing while something comes at it, the AGV backs straight up over the
// ground it came over (agv/back_up.hpp); never where it has not been, never
// into a return it remembers, never when off. With when_shut (the default) it
// also backs out of a dead end once recovery finds nothing clear.
TEST(Planner, BacksUpFromWhatComesAtTheWaitingAgv) {
  PlannerConfig cfg;
  const GlobalPath path = straight_path();
  std::vector<float> stop = straight_ahead(cfg);
  stop.back() = 1.0f;
  struct Run {
    std::vector<Decision> decisions;
    bool backed() const {
      for (const Decision& d : decisions)
        if (d.reason == DecisionReason::backing_up) return true;
      return false;
    }
  };
  // It came from x = 0.5 to 2 (poses 5 cm and 0.1 s apart; `came`) or stood
  // at 2 all along, then stands there for `seconds` with `scene(i)` in view
  // and `behind` passed on the way.
  auto run = [&](const PlannerConfig& c, bool came, const std::function<std::vector<Circle>(int)>& scene, double seconds,
                 std::vector<Circle> behind = {}) {
    auto planner = std::move(Planner::create(compile(constant_actor(c, stop)), c)).value();
    Run out;
    double t = 100.0;
    if (came)
      for (double x = 0.5; x < 2.0 - 1e-9; x += 0.05, t += 0.1) {
        std::vector<Circle> seen = behind;
        for (const Circle& o : scene(0)) seen.push_back(o);
        planner.decide(scan_of(c, {x, 0, 0}, seen), {x, 0, 0}, path, 0.0, -1.0, t);
      }
    for (int i = 0; 0.1 * i <= seconds + 1e-9; ++i, t += 0.1) {
      const Pose2 pose{2, 0, 0};  // what is tested is when it starts; the pose stays
      out.decisions.push_back(planner.decide(scan_of(c, pose, scene(i)), pose, path, 0.0, -1.0, t));
    }
    return out;
  };
  // A cart 1 m ahead of o, coming at 0.15 m/s.
  const auto cart = [](int i) { return std::vector<Circle>{{{3.3 - 0.015 * i, 0.0}, 0.3}}; };
  const Run came = run(cfg, true, cart, 1.5);
  ASSERT_TRUE(came.backed());
  int first = 0;
  while (came.decisions[first].reason != DecisionReason::backing_up) ++first;
  EXPECT_GE(first, 6) << "not before the cart came " << cfg.back_up.approach << " m nearer";
  EXPECT_DOUBLE_EQ(came.decisions[first].speed, -cfg.back_up.speed);
  EXPECT_EQ(came.decisions[first].curvature, 0.0);
  EXPECT_FALSE(came.decisions[first].stop);
  for (std::size_t i = first; i < came.decisions.size(); ++i)
    EXPECT_EQ(came.decisions[i].reason, DecisionReason::backing_up) << "once started, it backs up its distance: " << i;
  EXPECT_FALSE(run(cfg, false, cart, 1.5).backed()) << "it never was behind where it stands";
  // A person walking at 1 m/s into the front flank (about 60 degrees off the
  // heading, on a line that meets the front corner) is backed away from at
  // escape_speed; the same person coming head-on, and the cart, at `speed`.
  const auto first_back_up = [](const Run& r) {
    for (const Decision& d : r.decisions)
      if (d.reason == DecisionReason::backing_up) return d.speed;
    return 0.0;
  };
  const auto flank = [](int i) { return std::vector<Circle>{{{2.55, 1.25 - 0.1 * i}, 0.3}}; };
  const auto head_on = [](int i) { return std::vector<Circle>{{{3.6 - 0.1 * i, 0.0}, 0.3}}; };
  EXPECT_DOUBLE_EQ(first_back_up(run(cfg, true, flank, 1.0)), -cfg.back_up.escape_speed);
  EXPECT_DOUBLE_EQ(first_back_up(run(cfg, true, head_on, 1.0)), -cfg.back_up.speed);
  // A post it passed, beside its trail and inside even the shortest back-up's
  // swept box, out of the laser's sight now.
  EXPECT_FALSE(run(cfg, true, cart, 1.5, {Circle{{1.6, 0.235}, 0.01}}).backed());
  EXPECT_TRUE(run(cfg, true, cart, 1.5, {Circle{{1.5, 0.6}, 0.01}}).backed()) << "a post outside the box does not matter";
  const auto still = [](int) { return std::vector<Circle>{{{3.3, 0.0}, 0.3}}; };
  EXPECT_FALSE(run(cfg, true, still, 1.5).backed()) << "something standing is waited for";
  PlannerConfig off = cfg;
  off.back_up.enabled = false;
  EXPECT_FALSE(run(off, true, cart, 1.5).backed());
  // A wall across the aisle: recovery finds nothing clear after stuck_after.
  const auto wall = [](int) { return std::vector<Circle>{{{2.55, -0.6}, 0.3}, {{2.55, 0.0}, 0.3}, {{2.55, 0.6}, 0.3}}; };
  EXPECT_TRUE(run(cfg, true, wall, 3.0).backed()) << "when_shut is on by default";
  PlannerConfig wait = cfg;
  wait.back_up.when_shut = false;
  EXPECT_FALSE(run(wait, true, wall, 3.0).backed()) << "without when_shut a dead end is waited in";
  // Started there (no trail behind): out of the dead end it backs straight,
  // under the vehicle's rear field, unless cold_start is off.
  const Run cold = run(cfg, false, wall, 3.0);
  ASSERT_TRUE(cold.backed()) << "cold_start is on by default";
  for (const Decision& d : cold.decisions) EXPECT_TRUE(d.reason != DecisionReason::backing_up || d.curvature == 0.0) << "straight back";
  PlannerConfig no_cold = cfg;
  no_cold.back_up.cold_start = false;
  EXPECT_FALSE(run(no_cold, false, wall, 3.0).backed());
  // A pose that does not follow the back-up (here it never changes; on a
  // vehicle its rear field holds it, or the localisation froze) ends it
  // after twice the time its distance takes: 5 s at 0.2 m/s for 0.5 m.
  const Run frozen = run(cfg, true, wall, 12.0);
  int longest = 0;
  for (int i = 0, run_length = 0; i < static_cast<int>(frozen.decisions.size()); ++i) {
    run_length = frozen.decisions[i].reason == DecisionReason::backing_up ? run_length + 1 : 0;
    longest = std::max(longest, run_length);
  }
  EXPECT_GE(longest, 45);
  EXPECT_LE(longest, 51) << "2 * distance / speed, and a decision";
}

// Where the whole back_up.distance is not clear behind (a post it passed
// stands in the far end of the swept box), it backs up as far as is clear,
// down to min_distance: a little room lets the tentacles turn out.
TEST(Planner, BacksUpAsFarAsIsClear) {
  PlannerConfig cfg;
  const GlobalPath path = straight_path();
  std::vector<float> stop = straight_ahead(cfg);
  stop.back() = 1.0f;
  const std::vector<Circle> wall{{{2.55, -0.6}, 0.3}, {{2.55, 0.0}, 0.3}, {{2.55, 0.6}, 0.3}};
  // Came from x = 0.5 to 2 past `behind`, shut in there by the wall: how far
  // its first back-up takes it, driving the commanded speed.
  auto backed = [&](const PlannerConfig& c, const std::vector<Circle>& behind) {
    auto planner = std::move(Planner::create(compile(constant_actor(c, stop)), c)).value();
    std::vector<Circle> seen = behind;
    seen.insert(seen.end(), wall.begin(), wall.end());
    double t = 100.0;
    for (double x = 0.5; x < 2.0 - 1e-9; x += 0.05, t += 0.1) planner.decide(scan_of(c, {x, 0, 0}, seen), {x, 0, 0}, path, 0.0, -1.0, t);
    Pose2 pose{2, 0, 0};
    double speed = 0.0, from = -1.0;
    for (int i = 0; i < 80; ++i, t += 0.1) {
      const Decision d = planner.decide(scan_of(c, pose, seen), pose, path, speed, -1.0, t);
      if (d.reason != DecisionReason::backing_up && from >= 0.0) break;
      if (d.reason == DecisionReason::backing_up && from < 0.0) from = pose.x;
      speed = d.speed;
      pose.x += 0.1 * speed;
    }
    return from < 0.0 ? 0.0 : from - pose.x;
  };
  EXPECT_NEAR(backed(cfg, {}), cfg.back_up.distance, 0.021);
  // The 0.5 m box reaches back to x = 1.1, the 0.4 m one to 1.2.
  const std::vector<Circle> post{Circle{{1.15, 0.235}, 0.01}};
  EXPECT_NEAR(backed(cfg, post), cfg.back_up.distance - cfg.back_up.distance_step, 0.021);
  PlannerConfig whole = cfg;
  whole.back_up.min_distance = whole.back_up.distance;
  EXPECT_EQ(backed(whole, post), 0.0) << "no shorter back-up than min_distance";
  // Returns remembered where the body stands now (a cart that has left since,
  // seen inside the body; one at its flank) do not stop a straight back-up.
  const std::vector<Circle> inside{Circle{{1.88, -0.06}, 0.01}, Circle{{2.0, 0.235}, 0.01}};
  EXPECT_NEAR(backed(cfg, inside), cfg.back_up.distance, 0.021);
}

// An AGV that came in round a bend backs out along the way it came (the arc
// its trail gives), not straight back off its trail, and so backs farther.
TEST(Planner, BacksUpAlongTheWayItCame) {
  PlannerConfig cfg;
  const GlobalPath path = straight_path();
  std::vector<float> stop = straight_ahead(cfg);
  stop.back() = 1.0f;
  const std::vector<Circle> wall{{{2.55, -0.6}, 0.3}, {{2.55, 0.0}, 0.3}, {{2.55, 0.6}, 0.3}};
  struct Backed {
    double curvature = 0.0, distance = 0.0;  // of its first back-up
    std::size_t allocations = 0;             // by the decisions that stood and backed up
  };
  // A left quarter circle of radius 1 m from (1, 1) heading -y to (2, 0)
  // heading +x, shut in there by the wall; it drives what it is told.
  auto back_up = [&](const PlannerConfig& c) {
    auto planner = std::move(Planner::create(compile(constant_actor(c, stop)), c)).value();
    double t = 100.0;
    for (int i = 0; i <= 40; ++i, t += 0.1) {
      const double a = -M_PI / 2 + M_PI / 2 * i / 40;
      const Pose2 pose{2.0 + std::sin(a), 1.0 - std::cos(a), a};
      planner.decide(scan_of(c, pose, wall), pose, path, 0.0, -1.0, t);
    }
    Pose2 pose{2.0, 0.0, 0.0};
    double speed = 0.0;
    Backed out;
    bool started = false;
    for (int i = 0; i < 80; ++i, t += 0.1) {
      const std::vector<float> scan = scan_of(c, pose, wall);
      const std::size_t before = testing::allocations();
      const Decision d = planner.decide(scan, pose, path, speed, -1.0, t);
      out.allocations += testing::allocations() - before;
      if (d.reason != DecisionReason::backing_up && started) break;
      if (d.reason == DecisionReason::backing_up) started = true, out.curvature = d.curvature, out.distance += -0.1 * d.speed;
      speed = d.speed;
      pose = drive_arc(pose, d.curvature, 0.1 * speed);
    }
    return out;
  };
  const Backed along = back_up(cfg);
  EXPECT_NEAR(along.curvature, 1.0, 0.02) << "the circle it came along";
  EXPECT_NEAR(along.distance, cfg.back_up.distance, 0.021) << "the whole distance: it stays on its trail";
  EXPECT_EQ(along.allocations, 0u);
  PlannerConfig straight = cfg;
  straight.back_up.along_trail = false;
  const Backed off = back_up(straight);
  EXPECT_EQ(off.curvature, 0.0);
  EXPECT_GT(off.distance, 0.0);
  EXPECT_LT(off.distance, along.distance - 0.05) << "straight back leaves the trail sooner";
}

// A stop for something closing in fast holds for shield.closing_hold: a
// person who steps in and then stands is not driven at the next scan.
TEST(Planner, AStopForSomethingClosingInFastHolds) {
  PlannerConfig cfg;
  const GlobalPath path = straight_path();
  auto planner = std::move(Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg)).value();
  const Pose2 pose{2, 0, 0};
  std::vector<Decision> d;
  // Standing; a person 1.5 m ahead steps 0.12 m nearer in one scan (1.2 m/s), then stands.
  for (int i = 0; i < 20; ++i) {
    const double x = i == 0 ? 3.92 : 3.8;
    d.push_back(planner.decide(scan_of(cfg, pose, {Circle{{x, 1.0}, 0.3}, Circle{{x, 0.0}, 0.3}}), pose, path, 0.0, -1.0, 50.0 + 0.1 * i));
  }
  ASSERT_EQ(d[1].reason, DecisionReason::shield_stop) << "closing in at 1.2 m/s, 1.2 m off";
  for (int i = 2; i <= 10; ++i) EXPECT_EQ(d[i].speed, 0.0) << "held " << i;
  EXPECT_GT(d[12].speed, 0.0) << "after closing_hold it drives where the shield lets it";
  PlannerConfig no_hold = cfg;
  no_hold.shield.closing_hold = 0.0;
  auto other = std::move(Planner::create(compile(constant_actor(no_hold, straight_ahead(no_hold))), no_hold)).value();
  Decision second;
  for (int i = 0; i < 3; ++i) {
    const double x = i == 0 ? 3.92 : 3.8;
    second = other.decide(scan_of(no_hold, pose, {Circle{{x, 1.0}, 0.3}, Circle{{x, 0.0}, 0.3}}), pose, path, 0.0, -1.0, 50.0 + 0.1 * i);
  }
  EXPECT_GT(second.speed, 0.0) << "without the hold, the next scan drives";
  // A return that flickers (there for one scan, gone the next) holds nothing.
  auto flicker = std::move(Planner::create(compile(constant_actor(cfg, straight_ahead(cfg))), cfg)).value();
  std::vector<Decision> f;
  for (int i = 0; i < 4; ++i) {
    std::vector<Circle> seen{Circle{{3.92, 1.0}, 0.3}};
    if (i == 1) seen.push_back(Circle{{3.8, 0.0}, 0.3});
    if (i == 0) seen.push_back(Circle{{3.92, 0.0}, 0.3});
    f.push_back(flicker.decide(scan_of(cfg, pose, seen), pose, path, 0.0, -1.0, 50.0 + 0.1 * i));
  }
  ASSERT_EQ(f[1].reason, DecisionReason::shield_stop);
  EXPECT_GT(f[3].speed, 0.0) << "gone at the next scan: no hold";
}

// A vehicle told to drive that does not move (its own safety field holds it)
// stands too: after recovery.stuck_after without progress, recovery drives
// slower; one that moves, or one whose poses do not follow the commands
// (check_progress off), keeps driving the policy's tentacle. A recovery move
// the field holds as well ends after recovery.no_progress_after as shut: the
// AGV backs up, here straight under its rear field (a cold start: it has
// never driven, so there is no trail behind).
TEST(Planner, NoProgressWhileDrivingCountsAsStanding) {
  PlannerConfig cfg;
  const GlobalPath path = straight_path();
  auto run = [&](const PlannerConfig& c, double step_m) {
    auto planner = std::move(Planner::create(compile(constant_actor(c, straight_ahead(c))), c)).value();
    std::vector<Decision> out;
    for (int i = 0; i <= 35; ++i) {
      const Pose2 pose{2 + step_m * i, 0, 0};
      out.push_back(planner.decide(scan_of(c, pose, {}), pose, path, 0.5, -1.0, 100.0 + 0.1 * i));
    }
    return out;
  };
  const std::vector<Decision> held = run(cfg, 0.0);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(held[i].reason, DecisionReason::driving) << i;
  for (int i = 20; i < 30; ++i) {
    EXPECT_EQ(held[i].reason, DecisionReason::recovery) << i;
    EXPECT_DOUBLE_EQ(held[i].speed, cfg.recovery.speed) << i;
  }
  for (int i = 31; i <= 35; ++i) {  // within a decision of no_progress_after (1 s) of recovery
    EXPECT_EQ(held[i].reason, DecisionReason::backing_up) << i;
    EXPECT_DOUBLE_EQ(held[i].speed, -cfg.back_up.speed) << i;
    EXPECT_EQ(held[i].curvature, 0.0) << "straight: there is no trail to follow";
  }
  PlannerConfig no_cold = cfg;
  no_cold.back_up.cold_start = false;
  for (const Decision& d : run(no_cold, 0.0)) EXPECT_NE(d.reason, DecisionReason::backing_up) << "no trail, no back-up";
  for (const Decision& d : run(cfg, 0.01)) EXPECT_EQ(d.reason, DecisionReason::driving) << "1 cm a decision is progress";
  PlannerConfig replayed = cfg;
  replayed.recovery.check_progress = false;
  for (const Decision& d : run(replayed, 0.0)) EXPECT_EQ(d.reason, DecisionReason::driving);
}

}  // namespace
}  // namespace agv
