#pragma once
// Giving way at an obstacle on the AGV's own side, as drivers wait at a car
// parked on theirs. AGVs keep right, so one that swerves into the left half
// of the aisle round an obstacle on its side meets what comes the other way
// there, nose to nose in the one gap beside the obstacle, where neither can
// pass and each waits for the other (README: most timeouts of random-dynamic
// and multi-agv; a blind AGV drives into it). A forward move waits while
//   - the AGV is not yet in the oncoming half (left of its path by more than
//     `own_half`; one already there is passing and drives on),
//   - the move would take it there (`ahead` metres along the commanded
//     tentacle o lies farther left than own_half), and
//   - a mover (agv/movers.hpp) ahead of o within `range`, matched over
//     min_matched scans, in the oncoming half, comes the other way along the
//     path at min_speed or faster (an AGV; a person crossing moves across).
// The AGV then stands in its own half until the mover has passed; the shield
// and backing up away from what comes at it go on as before. `keep_left`
// mirrors it for sites that drive on the left.
#include "agv/global_path.hpp"
#include "agv/movers.hpp"
#include "agv/state_builder.hpp"
#include "agv/status.hpp"

namespace agv {

struct GiveWayConfig {
  bool enabled = true;
  bool keep_left = false;   // the oncoming half is the right one
  double own_half = 0.2;    // [m] left of the path (right with keep_left) still counted as its own half
  double ahead = 1.0;       // [m] along the commanded tentacle where the move is judged
  double range = 6.0;       // [m] from o, at most, of a mover given way to
  double min_speed = 0.15;  // [m/s] against the path's direction, at least
  int min_matched = 3;      // scans the mover's velocity has been matched over, at least
  MoverConfig movers;

  Status validate() const;  // every value within its bounds, the movers' too, named if not
};

class GiveWay {
 public:
  explicit GiveWay(const StateSpec& spec) : tracker_(spec.laser.beams) {}

  // Once per decision, after StateBuilder::build: follows the movers.
  void observe(const GiveWayConfig& cfg, const StateBuilder& builder);
  // Whether a forward move along `curvature` from `pose` waits (the
  // projection is the builder's, onto the path the AGV follows).
  bool waits(const GiveWayConfig& cfg, const Pose2& pose, const PathProjection& projection, double curvature) const;

 private:
  bool oncoming_mover(const GiveWayConfig& cfg, const BodyFrame& frame, const PathProjection& projection) const;
  MoverTracker tracker_;
};

}  // namespace agv
