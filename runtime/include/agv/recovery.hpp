#pragma once
// Recovery (after Nav2's recovery behaviours and progress checker): when the
// AGV has stood for `stuck_after` seconds although nothing moves towards it
// (the policy chose to stop, or the shield stopped it for something that
// stands), it drives on for up to `drive_time` seconds on the tentacle whose
// collision zone D_s is clear along its whole length (else for the shield's
// braking distance) and whose end lies nearest p_target, at `speed`; as soon
// as the policy drives by itself (or something closes in, or nothing is
// clear), control is the policy's again.
//
// A learned policy can stop in front of an obstacle with a way round it
// clear, and stand there for good: on a vehicle that is a blocked aisle.
// Recovery commands meet the shield's own standard for free D_s.
//
// Progress (after Nav2's progress checker): an AGV told to drive that has
// not moved `progress_radius` in `stuck_after` seconds stands too. Something
// the planner does not see holds it, most often the vehicle's own safety
// laser, whose protective field ahead stops it for an AGV waiting there on
// the same errand; recovery then drives slower on a clear tentacle, which
// that field lets through. A recovery move that itself makes no progress for
// `no_progress_after` (the field holds that one too: an AGV nose to an
// obstacle, whose tentacles the shield finds clear for its braking distance
// but whose field ahead is not) ends as `shut`, as if nothing were clear:
// agv/back_up.hpp backs up then, where recovery alone would retry the same
// move every stuck_after for good (README: an AGV of multi-agv nose to an
// obstacle stood all episode).
#include <optional>

#include "agv/safety_shield.hpp"
#include "agv/state_builder.hpp"
#include "agv/status.hpp"
#include "agv/tentacles.hpp"

namespace agv {

struct RecoveryConfig {
  bool enabled = true;
  double stuck_after = 2.0;  // [s] standing with a clear way before recovering
  double drive_time = 2.0;   // [s] of recovery, at most, before the policy has its turn again
  double speed = 0.3;        // [m/s]
  bool check_progress = true;     // off where poses do not follow the commands (a replayed log)
  double progress_radius = 0.05;  // [m]: driving that moves less in stuck_after is standing
  double no_progress_after = 1.0; // [s] of a recovery move that moves less than progress_radius: shut (with check_progress)

  Status validate() const;  // every value within its bounds, named if not
};

struct RecoveryMove {
  int k = 0;  // of the family
  double curvature = 0.0;
  double speed = 0.0;
};

// What a step() found: a move when it is time to recover; `shut` when it
// looked for a clear tentacle and found none (agv/back_up.hpp backs up then).
struct RecoveryStep {
  std::optional<RecoveryMove> move;
  bool shut = false;
};

class Recovery {
 public:
  // Once per decision, with the scan's stamp [s], whether the AGV stands for
  // no moving reason, and held()'s answer for this decision.
  RecoveryStep step(const RecoveryConfig& cfg, const ShieldConfig& shield, bool standing, bool held, double stamp,
                    const StateBuilder& builder, const TentacleFamily& family, Vec2 target);
  // Once per decision, before step(): whether the AGV, told to drive
  // (`driving`), has made no progress from `position` (world frame) for
  // cfg.stuck_after seconds.
  bool held(const RecoveryConfig& cfg, bool driving, Vec2 position, double stamp);
  // Once per decision, after the planner's last word: whether its command is
  // a recovery move (`driven`), and where the AGV is.
  void commanded(const RecoveryConfig& cfg, bool driven, Vec2 position, double stamp);
  void reset() { standing_since_ = recovering_until_ = -1.0; }

 private:
  double standing_since_ = -1.0, recovering_until_ = -1.0;
  // Since when the AGV, told to move, has stayed within `radius` of `from`.
  struct Stall {
    Vec2 from;
    double since = -1.0;  // < 0: not told to move
    void track(bool moving, Vec2 position, double stamp, double radius);
  };
  Stall driving_;   // the policy's drive (held())
  Stall recovery_;  // the recovery moves commanded (commanded())
};

}  // namespace agv
