#pragma once
// Backing up (after Nav2's BackUp behaviour): tentacles only drive forwards,
// so an AGV facing a dead end (an obstacle beside a wall, another AGV nose to
// nose in the one gap) or something driving at it while it waits could
// otherwise only stand. It backs up at `speed` for up to `distance`, straight
// or, out of a dead end, the way it came (`along_trail`: the arc from o back
// to where its trail lies `distance` behind, where that is clear at least as
// far; an AGV that came in round a bend or out of a swerve has no straight
// way back over its trail). Away from a mover it backs straight: an arc
// swings the rear sideways, across a mover's way (README: at-fault contacts).
// It backs up:
//   - when, while the AGV stands, the nearest return in a sector ahead has
//     come `approach` nearer than when it stopped and lies within
//     `approach_within` (something drives or walks at it; standing still
//     only waits to be hit), faster (escape_speed) when that is a person
//     walking into the front flank, and
//   - with `when_shut` (on by default), when recovery (agv/recovery.hpp)
//     found no tentacle clear after the AGV stood for recovery.stuck_after:
//     two AGVs nose to nose in the one gap beside an obstacle otherwise
//     stand for good (README: a point or two gained in the suites with other
//     AGVs, no collision, since the simulator's ego has its rear field too).
//     With `cold_start` (on by default) also where the memory holds no trail
//     behind at all (the AGV has not driven since it started, or stood
//     longer than keep_for): straight back over ground the laser never saw,
//     which only the vehicle's rear protective field guards. Every AGV that
//     reverses has one (ISO 3691-4 asks for protection in each direction of
//     travel); one without must turn cold_start off. Without it an AGV started
//     nose to an obstacle stands for good (README: multi-agv).
// Only over ground its body came over (a cold start aside) within the rear
// memory's keep_for (agv/rear_memory.hpp), and only while no return, remembered or in this
// scan, comes deeper into the body's footprint (D_s's width) as it backs:
// what the rear face sweeps over, `margin` beyond the end, and on an arc what
// the turning sides meet. The laser sees nothing straight behind: what entered there unseen
// since the AGV drove through is the vehicle's rear safety field's to stop.
#include <optional>
#include <vector>

#include "agv/rear_memory.hpp"
#include "agv/state_builder.hpp"
#include "agv/status.hpp"

namespace agv {

struct BackUpConfig {
  bool enabled = true;
  bool when_shut = true;         // also when recovery finds every tentacle blocked
  bool cold_start = true;        // and then, with no trail behind, straight back under the vehicle's rear field
  double distance = 0.5;         // [m] per back-up, where that is clear
  double min_distance = 0.1;     // [m]: no back-up shorter than this
  double distance_step = 0.1;    // [m] shorter each try between distance and min_distance
  double speed = 0.2;            // [m/s] of reversing
  // Away from a person walking into the front flank: a return at least
  // escape_bearing off the heading that itself approaches
  // (StateBuilder::sector_approach) at escape_min_approach or faster, more
  // than an AGV drives. At `speed` a person at about 1 m/s still reaches the
  // front corner (README: crossing's contacts while backing).
  double escape_speed = 0.4;         // [m/s]
  double escape_bearing = 0.785;     // [rad] (45 deg)
  double escape_min_approach = 0.6;  // [m/s]
  double body_rear = 0.3;        // [m] from o to the rear face (L_r / 2)
  double margin = 0.1;           // [m] beyond the swept box's end
  double approach = 0.1;         // [m] nearer than when it stopped: something comes at the AGV
  double approach_within = 1.0;  // [m] of o
  bool along_trail = true;       // out of a dead end, also along the arc the trail gives
  double max_curvature = 2.0;    // [1/m] of that arc (R_min's 0.5 m: the tightest the AGV came in on)
  RearMemoryConfig memory;

  Status validate() const;  // every value within its bounds, the memory's too, named if not
};

// A back-up: reversing at `speed` (> 0) along the arc of `curvature` (the
// AGV's o moves back along the circle it would drive forwards at it).
struct BackUpMove {
  double speed = 0.0;
  double curvature = 0.0;
};

class BackUp {
 public:
  // `body_front`: from o to the front face (ShieldConfig::body_front).
  BackUp(const BackUpConfig& cfg, const StateSpec& spec, double body_front);

  // Once per decision, after StateBuilder::build and recovery. `standing`:
  // the AGV is stopped (or held); `shut`: recovery found no tentacle clear.
  // The move when it is to back up now.
  std::optional<BackUpMove> step(const BackUpConfig& cfg, const Pose2& pose, double stamp, bool standing, bool shut,
                                 const StateBuilder& builder);

 private:
  // Of the sectors ahead whose nearest return has come `approach` nearer
  // since the AGV stopped and lies within approach_within, the one closing
  // in fastest; -1 when there is none.
  int approaching_sector(const BackUpConfig& cfg, const StateBuilder& builder) const;
  // How far o can go back along the arc of `curvature`, up to `limit`: to
  // the first strip after which the footprint takes in a return (in this
  // scan or remembered) or its centre line leaves the trail.
  double free_behind(const BackUpConfig& cfg, const Pose2& pose, double stamp, double curvature, double limit,
                     const StateBuilder& builder);
  // A box (body frame) that holds the footprint wherever o is on the arc
  // back to `limit`.
  Box sweep_bounds(double curvature, double limit) const;
  // The longest back-up along `curvature`, of distance, distance -
  // distance_step, ... down to min_distance, that is clear with `margin` to
  // spare; 0 when none is.
  double clear_distance(const BackUpConfig& cfg, const Pose2& pose, double stamp, double curvature, const StateBuilder& builder);
  // The arc from o back to where the trail lies `distance` behind.
  std::optional<double> trail_curvature(const BackUpConfig& cfg, const Pose2& pose, double stamp) const;

  RearMemory memory_;
  Box body_;  // the trail's footprint: D_s's width, from the rear face to the front
  std::vector<Vec2> near_;  // returns near o for free_behind, body frame (room for all: no allocation)
  std::vector<float> range_at_stop_;  // sector minima where the AGV came to rest
  Vec2 stop_position_;
  bool have_stop_ranges_ = false;
  bool backing_ = false;
  Vec2 from_;              // where the back-up under way started
  double since_ = 0.0;     // and when
  BackUpMove move_;        // of the back-up under way
  double distance_ = 0.0;  // its length
  bool cold_ = false;      // set as each back-up starts: no trail at all (cold_start), free_behind asks for none
};

}  // namespace agv
