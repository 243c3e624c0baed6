#pragma once
// agv::Planner: the vehicle API. State spec + compiled actor + action decode
// + safety shield. One planner per control thread; decide() allocates
// nothing, takes microseconds, and never throws.
//
//   auto model = agv::CompiledModel::load_file("models/agv_actor.onnx");
//   auto planner = agv::Planner::create(*model, agv::PlannerConfig{});
//   agv::Decision d = planner->decide(scan, pose, path);   // every 0.1 s
#include <memory>
#include <optional>
#include <string>
#include <span>
#include <vector>

#include "agv/action.hpp"
#include "agv/back_up.hpp"
#include "agv/give_way.hpp"
#include "agv/global_path.hpp"
#include "agv/model_self_test.hpp"
#include "agv/onnx_model.hpp"
#include "agv/recovery.hpp"
#include "agv/safety_shield.hpp"
#include "agv/scan_resampler.hpp"
#include "agv/state_builder.hpp"

namespace agv {

struct PlannerConfig {
  StateSpec spec;
  ActionDecodeConfig action;
  ShieldConfig shield;
  double arrival_tolerance = 0.0;  // [m] of arc length short of the path's end where it has arrived and stops (0: at the end)
  double max_off_path = 2.0;       // [m] from the path: beyond it, stop (the path no longer describes where the AGV is)
  bool require_self_test = true;  // refuse models that fail agv/model_self_test.hpp (digest, bounds, golden set)
  SelfTestLimits self_test;
  // The vehicle's own scanners (agv/scan_resampler.hpp), for decide() with
  // LaserScans; empty: scans come as the model's own scanner's ranges.
  std::vector<ScannerInfo> scanners;
  UnseenRule unseen = UnseenRule::occupied;  // how model beams no scanner sees are read
  // The lane's edges written into the scan where nearer than what the laser
  // saw (agv/lane_returns.hpp): the model trained with walled aisles in view.
  bool lane_returns = true;
  RecoveryConfig recovery;  // drive on when the AGV stands with a clear way (agv/recovery.hpp)
  BackUpConfig back_up;     // back out of a dead end, or away from what comes at a waiting AGV (agv/back_up.hpp)
  GiveWayConfig give_way;   // wait in its own half for an AGV coming the other way in the oncoming one (agv/give_way.hpp)
};

struct DecisionTimings {
  double state_us = 0, forward_us = 0, shield_us = 0, total_us = 0;
};

// Why a decision drives or stops, in order of precedence.
enum class DecisionReason {
  bad_input,    // the scan, pose or path could not be used (status says how): stop
  arrived,      // within arrival_tolerance of the path's end: stop
  off_path,     // farther than max_off_path from the path: stop
  shield_stop,  // the shield found nothing safe, or something closing in: stop
  policy_stop,  // the actor chose to stop
  recovery,     // the AGV stood for recovery.stuck_after with a clear way: on the clear tentacle nearest the target
  backing_up,   // back the way it came, or straight (speed < 0): the way ahead is shut, or something comes at the waiting AGV
  giving_way,   // a forward move into the oncoming half waits for what comes the other way there: stop
  driving,      // on the actor's tentacle, or the shield's nearest safe one (shield_intervened)
};
const char* to_string(DecisionReason r);

struct Decision {
  Status status;            // not ok: bad input; the command is then a stop
  DecisionReason reason = DecisionReason::bad_input;
  int tentacle = 0;         // index in the action's family
  double curvature = 0.0;   // [1/m]
  double speed = 0.0;       // [m/s]; 0 = stop, < 0 backing up (along `curvature`: o moves back on its circle)
  bool stop = true;
  bool shield_intervened = false;
  int blind_sectors = 0;    // sectors of this scan too full of invalid beams to see (read as occupied)
  Action action;            // what the actor chose, before the shield
  DecisionTimings timings;
};

class Planner {
 public:
  // Refuses a model whose contract metadata or sizes differ from `cfg`
  // (ModelFault::contract_mismatch; status mismatch or invalid_argument), or
  // that fails its self-test (self_test_failed, out_of_range). Each check runs
  // once. The state version is the model's: cfg.spec with the version whose
  // hash the model carries (a v1 model gets v1 states, a v2 model v2), so a
  // vehicle configured once drives models of either version.
  static Result<Planner, ModelError> create(std::shared_ptr<const CompiledModel> model, const PlannerConfig& cfg = {});

  const PlannerConfig& config() const { return cfg_; }
  const CompiledModel& model() const { return session_.model(); }
  // Reserves room for this path's edges so that decide() never allocates.
  void prepare(const GlobalPath& path) { builder_.prepare(path); }

  // `speed` defaults to the last commanded speed; `goal_s` caps p_target
  // (default: the path end).
  Decision decide(std::span<const float> scan, const Pose2& pose, const GlobalPath& path);
  // `stamp`: when the scan was taken [s] on any monotonic clock (S_motion and
  // the shield's closing speeds come from the time between scans); < 0: now,
  // on the planner's steady clock. `yaw_rate`: the measured turn rate
  // [rad/s, counter-clockwise] (odometry's angular z), for the closing
  // speeds where the pose does not follow the motion (Observation::yaw_rate).
  Decision decide(std::span<const float> scan, const Pose2& pose, const GlobalPath& path, double speed, double goal_s,
                  double stamp = -1.0, double yaw_rate = kUnknownYawRate);

  // From the vehicle's scanners (config().scanners, one scan each, in that
  // order), resampled onto the model's scanner first; allocation-free.
  Decision decide(std::span<const LaserScan> scans, const Pose2& pose, const GlobalPath& path, double speed, double goal_s,
                  double stamp = -1.0, double yaw_rate = kUnknownYawRate);
  // The model's sectors that config().scanners leave blind (more than
  // blind_share of their beams unseen), by name ("sector 0 (-120..-100 deg)");
  // read as config().unseen says. Empty without scanners.
  const std::vector<std::string>& unseen_sectors() const { return unseen_sectors_; }

  double last_speed() const { return last_speed_; }
  const StateBuilder& state_builder() const { return builder_; }
  std::span<const float> last_state() const { return state_; }

 private:
  Planner(std::shared_ptr<const CompiledModel> model, const PlannerConfig& cfg);

  PlannerConfig cfg_;
  Session session_;
  StateBuilder builder_;
  std::vector<float> state_, output_;
  std::optional<ScanResampler> resampler_;
  std::vector<float> model_scan_;  // the resampled scan
  std::vector<std::string> unseen_sectors_;
  Recovery recovery_;
  BackUp back_up_;
  GiveWay give_way_;
  double last_speed_ = 0.0;
  void hold_stop_for_closing(ShieldResult& s, double stamp);
  double closing_until_ = -1.0;  // [s] the shield's stop for something closing in holds until then
  int pending_sector_ = -1;      // a fast closing return seen in the last scan, in this sector
  double pending_range_ = 0.0;   // [m] at this range
};

}  // namespace agv
