#include "agv/planner.hpp"

#include <chrono>
#include <cmath>

#include "agv/model_contract.hpp"
#include "agv/model_self_test.hpp"

namespace agv {
namespace {

using Clock = std::chrono::steady_clock;
double micros(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

}  // namespace

const char* to_string(DecisionReason r) {
  switch (r) {
    case DecisionReason::bad_input: return "bad_input";
    case DecisionReason::arrived: return "arrived";
    case DecisionReason::off_path: return "off_path";
    case DecisionReason::shield_stop: return "shield_stop";
    case DecisionReason::policy_stop: return "policy_stop";
    case DecisionReason::driving: return "driving";
  }
  return "unknown";
}

Result<Planner, ModelError> Planner::create(std::shared_ptr<const CompiledModel> model, const PlannerConfig& cfg) {
  if (!model) return Status{StatusCode::invalid_argument, "planner: no model"};
  AGV_RETURN_IF_ERROR(cfg.spec.validate());
  AGV_RETURN_IF_ERROR(cfg.action.validate());
  PlannerConfig chosen = cfg;
  const auto declared = model->metadata().find(metadata_keys::state_spec_hash);
  for (int v = 1; declared != model->metadata().end() && v <= StateSpec::kLatestVersion; ++v)
    if (declared->second == hash_to_hex(cfg.spec.with_version(v).hash())) chosen.spec = cfg.spec.with_version(v);
  if (Status s = check_model_contract(*model, chosen.spec, chosen.action); !s.ok()) return ModelError(s, ModelFault::contract_mismatch);
  if (cfg.require_self_test)
    if (auto t = run_model_self_test(model, cfg.self_test); !t.ok()) return t.error();
  return Planner(std::move(model), chosen);
}

Planner::Planner(std::shared_ptr<const CompiledModel> model, const PlannerConfig& cfg)
    : cfg_(cfg), session_(std::move(model)), builder_(cfg.spec), state_(cfg.spec.size()), output_(cfg.action.size()) {}

Decision Planner::decide(std::span<const float> scan, const Pose2& pose, const GlobalPath& path) {
  return decide(scan, pose, path, last_speed_, -1.0);
}

Decision Planner::decide(std::span<const float> scan, const Pose2& pose, const GlobalPath& path, double speed,
                         double goal_s, double stamp) {
  Decision d;
  const Clock::time_point t0 = Clock::now();
  if (stamp < 0.0) stamp = std::chrono::duration<double>(t0.time_since_epoch()).count();
  d.status = builder_.build({scan, pose, speed, &path, goal_s, stamp}, state_);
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
  const ShieldResult s = apply_shield(cfg_.shield, builder_, d.action);
  const Clock::time_point t3 = Clock::now();
  d.tentacle = s.k;
  d.curvature = s.curvature;
  d.speed = s.speed;
  d.shield_intervened = s.intervened;
  d.reason = d.action.stop ? DecisionReason::policy_stop : s.speed == 0.0 ? DecisionReason::shield_stop : DecisionReason::driving;
  // The path says where to go only near it and before its end.
  const PathProjection& p = builder_.projection();
  if (std::abs(p.lateral) > cfg_.max_off_path) d.reason = DecisionReason::off_path, d.speed = 0.0;
  if (p.s >= path.length() - cfg_.arrival_tolerance) d.reason = DecisionReason::arrived, d.speed = 0.0;
  d.stop = d.speed == 0.0;
  d.blind_sectors = builder_.blind_sectors();
  d.timings = {micros(t0, t1), micros(t1, t2), micros(t2, t3), micros(t0, t3)};
  last_speed_ = d.speed;
  return d;
}

}  // namespace agv
