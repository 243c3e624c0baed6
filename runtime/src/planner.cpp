#include "agv/planner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "agv/config_check.hpp"
#include "agv/model_contract.hpp"
#include "agv/model_self_test.hpp"

namespace agv {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kStillThere = 0.1;  // [m]: a return at most this much farther a scan later is the same one
double micros(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

// "sector 3 (-72..-48 deg)" for each sector with more than blind_share of its beams unseen.
std::vector<std::string> unseen_sector_names(const StateSpec& spec, std::span<const int> unseen) {
  std::vector<int> count(static_cast<std::size_t>(spec.sectors), 0), total(count.size(), 0);
  for (int i = 0; i < spec.laser.beams; ++i) ++total[static_cast<std::size_t>(spec.sector_of(i))];
  for (int i : unseen) ++count[static_cast<std::size_t>(spec.sector_of(i))];
  std::vector<std::string> names;
  const double span = (spec.laser.angle_max - spec.laser.angle_min) / spec.sectors * 180.0 / M_PI;
  for (int k = 0; k < spec.sectors; ++k) {
    if (count[k] <= spec.laser.blind_share * total[k]) continue;
    const double lo = spec.laser.angle_min * 180.0 / M_PI + k * span;
    char buf[64];
    std::snprintf(buf, sizeof buf, "sector %d (%.0f..%.0f deg)", k, lo, lo + span);
    names.emplace_back(buf);
  }
  return names;
}

}  // namespace

const char* to_string(DecisionReason r) {
  switch (r) {
    case DecisionReason::bad_input: return "bad_input";
    case DecisionReason::arrived: return "arrived";
    case DecisionReason::off_path: return "off_path";
    case DecisionReason::shield_stop: return "shield_stop";
    case DecisionReason::policy_stop: return "policy_stop";
    case DecisionReason::recovery: return "recovery";
    case DecisionReason::backing_up: return "backing_up";
    case DecisionReason::giving_way: return "giving_way";
    case DecisionReason::driving: return "driving";
  }
  return "unknown";
}

Result<Planner, ModelError> Planner::create(std::shared_ptr<const CompiledModel> model, const PlannerConfig& cfg) {
  if (!model) return Status{StatusCode::invalid_argument, "planner: no model"};
  AGV_RETURN_IF_ERROR(cfg.spec.validate());
  AGV_RETURN_IF_ERROR(cfg.action.validate());
  AGV_RETURN_IF_ERROR(cfg.shield.validate());
  AGV_RETURN_IF_ERROR(cfg.recovery.validate());
  AGV_RETURN_IF_ERROR(cfg.back_up.validate());
  AGV_RETURN_IF_ERROR(cfg.give_way.validate());
  AGV_RETURN_IF_ERROR(check_in_range({{"arrival_tolerance", cfg.arrival_tolerance, 0.0, 1000.0},
                                      {"max_off_path", cfg.max_off_path, 0.01, 1000.0}}));
  PlannerConfig chosen = cfg;
  const auto declared = model->metadata().find(metadata_keys::state_spec_hash);
  if (declared != model->metadata().end())
    if (auto spec = cfg.spec.version_with_hash(declared->second)) chosen.spec = *spec;
  if (Status s = check_model_contract(*model, chosen.spec, chosen.action); !s.ok()) return ModelError(s, ModelFault::contract_mismatch);
  if (cfg.require_self_test)
    if (auto t = run_model_self_test(model, cfg.self_test); !t.ok()) return t.error();
  Planner planner(std::move(model), chosen);
  if (!cfg.scanners.empty()) {
    auto r = ScanResampler::create(chosen.spec.laser, cfg.scanners, cfg.unseen);
    if (!r.ok()) return r.status();
    planner.model_scan_.resize(static_cast<std::size_t>(chosen.spec.laser.beams));
    planner.unseen_sectors_ = unseen_sector_names(chosen.spec, r->unseen_beams());
    planner.resampler_ = std::move(r).value();
  }
  return planner;
}

Decision Planner::decide(std::span<const LaserScan> scans, const Pose2& pose, const GlobalPath& path, double speed, double goal_s,
                         double stamp, double yaw_rate) {
  Status s = resampler_ ? resampler_->resample(scans, model_scan_)
                        : Status{StatusCode::invalid_argument, "decide with LaserScans needs PlannerConfig::scanners"};
  if (!s.ok()) {  // bad input: a stop, with the reason
    Decision d;
    d.status = std::move(s);
    last_speed_ = 0.0;
    return d;
  }
  if (stamp < 0.0 && !scans.empty() && scans.front().stamp >= 0.0) stamp = scans.front().stamp;
  return decide(model_scan_, pose, path, speed, goal_s, stamp, yaw_rate);
}

Planner::Planner(std::shared_ptr<const CompiledModel> model, const PlannerConfig& cfg)
    : cfg_(cfg),
      session_(std::move(model)),
      builder_(cfg.spec),
      state_(cfg.spec.size()),
      output_(cfg.action.size()),
      back_up_(cfg.back_up, cfg.spec, cfg.shield.body_front),
      give_way_(cfg.spec) {
  builder_.set_lane_returns(cfg.lane_returns);
}

// A stop for something closing in fast holds for closing_hold once the
// return is still there a scan later: a person walking across a sector can
// close in one scan and not the next, and must not be driven into in
// between. Only where the AGV's own turn was taken out of the closing
// speeds: a turn would otherwise hold it.
void Planner::hold_stop_for_closing(ShieldResult& s, double stamp) {
  const auto range = builder_.sector_range();
  if (pending_sector_ >= 0 && range[pending_sector_] <= pending_range_ + kStillThere)
    closing_until_ = stamp + cfg_.shield.closing_hold;
  pending_sector_ = -1;
  if (s.closing && s.closing_return.speed >= cfg_.shield.hold_min_closing && builder_.own_motion_exact())
    pending_sector_ = s.closing_return.sector, pending_range_ = range[pending_sector_];
  else if (s.speed > 0.0 && stamp < closing_until_ && closing_until_ - stamp <= cfg_.shield.closing_hold)  // (a clock gone back: no hold)
    s.speed = 0.0, s.intervened = s.closing = true;
}

Decision Planner::decide(std::span<const float> scan, const Pose2& pose, const GlobalPath& path) {
  return decide(scan, pose, path, last_speed_, -1.0);
}

Decision Planner::decide(std::span<const float> scan, const Pose2& pose, const GlobalPath& path, double speed,
                         double goal_s, double stamp, double yaw_rate) {
  Decision d;
  const Clock::time_point t0 = Clock::now();
  if (stamp < 0.0) stamp = std::chrono::duration<double>(t0.time_since_epoch()).count();
  d.status = builder_.build({scan, pose, speed, &path, goal_s, stamp, yaw_rate}, state_);
  const Clock::time_point t1 = Clock::now();
  if (!d.status.ok()) {  // bad input: a stop, with the reason
    last_speed_ = 0.0;
    d.timings.state_us = d.timings.total_us = micros(t0, t1);
    return d;
  }
  d.status = session_.run(state_, output_);
  const Clock::time_point t2 = Clock::now();
  if (!d.status.ok()) {
    last_speed_ = 0.0;
    return d;
  }
  d.action = decode_action(output_, cfg_.action);
  ShieldResult s = apply_shield(cfg_.shield, builder_, d.action);
  hold_stop_for_closing(s, stamp);
  const Clock::time_point t3 = Clock::now();
  d.tentacle = s.k;
  d.curvature = s.curvature;
  d.speed = s.speed;
  d.shield_intervened = s.intervened;
  d.reason = d.action.stop ? DecisionReason::policy_stop : s.speed == 0.0 ? DecisionReason::shield_stop : DecisionReason::driving;
  // Standing (stopped, or held where it is while told to drive) with nothing
  // moving towards it for long: recovery drives on. The motion check for the
  // recovery speed only when recovery could start.
  const bool stopped = cfg_.recovery.enabled && d.reason != DecisionReason::driving;
  const bool held = recovery_.held(cfg_.recovery, d.reason == DecisionReason::driving, pose.position(), stamp);
  const bool standing = (stopped || held) && !s.closing && !something_closes_in(cfg_.shield, builder_, cfg_.recovery.speed);
  const float* ego = state_.data() + cfg_.spec.ego_offset();
  const Vec2 target{ego[6] * cfg_.spec.lookahead, ego[7] * cfg_.spec.lookahead};
  const RecoveryStep recovery = recovery_.step(cfg_.recovery, cfg_.shield, standing, held, stamp, builder_, d.action.family, target);
  if (const auto& move = recovery.move) {
    d.tentacle = move->k, d.curvature = move->curvature, d.speed = move->speed;
    d.reason = DecisionReason::recovery;
  }
  // Something coming at the waiting AGV (or, with back_up.when_shut, the way
  // ahead shut): back up.
  if (const auto back = back_up_.step(cfg_.back_up, pose, stamp, d.speed == 0.0 || held, recovery.shut, builder_)) {
    d.tentacle = d.action.family.middle(), d.curvature = back->curvature, d.speed = -back->speed;
    d.reason = DecisionReason::backing_up;
  }
  // Into the oncoming half only when nothing comes the other way there.
  give_way_.observe(cfg_.give_way, builder_);
  if (d.speed > 0.0 && give_way_.waits(cfg_.give_way, pose, builder_.projection(), d.curvature))
    d.reason = DecisionReason::giving_way, d.speed = 0.0;
  // The path says where to go only near it and before its end.
  const PathProjection& p = builder_.projection();
  if (std::abs(p.lateral) > cfg_.max_off_path) d.reason = DecisionReason::off_path, d.speed = 0.0;
  if (p.s >= path.length() - cfg_.arrival_tolerance) d.reason = DecisionReason::arrived, d.speed = 0.0;
  d.stop = d.speed == 0.0;
  recovery_.commanded(cfg_.recovery, d.reason == DecisionReason::recovery, pose.position(), stamp);
  d.blind_sectors = builder_.blind_sectors();
  d.timings = {micros(t0, t1), micros(t1, t2), micros(t2, t3), micros(t0, t3)};
  last_speed_ = d.speed;
  return d;
}

}  // namespace agv
