#pragma once
// The safety shield (after Nav2's collision monitor): checked after the actor
// and before a command leaves the planner. If the chosen tentacle's
// collision zone D_s meets an obstacle or an edge within braking distance,
// take the nearest tentacle by curvature whose D_s is fully clear, else the
// nearest that is clear for the braking distance, else the nearest (the
// chosen one too) on which a lower speed stops in time, at that speed (no
// slower than slow_min_speed), else the nearest on which the body itself,
// with a narrow margin, has room to creep, else stop. Slowing lets the AGV through gaps
// that leave less room than braking from cruise speed needs: beside a pallet
// in a narrow aisle it used to stop short for good.
//
// Motion-aware: a return ahead (within ttc_half_angle of the heading) that
// moves towards the AGV by itself (StateBuilder::sector_closing, the AGV's own
// motion taken out) faster than min_closing_speed, with less than
// time_to_contact seconds until it reaches the body, stops the AGV: a person
// walking into the aisle is waited for, whatever the policy chose. Beside
// the heading (out to side_half_angle, just past abeam) only a return that
// itself comes at the AGV (StateBuilder::sector_approach: matched to where
// it was a scan ago, so an AGV or cart passing beside, which steps in front
// of the wall behind it, does not read as closing in) faster than an AGV
// drives counts: a person walking at the AGV's flank stops it. It stays a
// veto: the shield never drives where the policy did not choose to.
#include <cmath>

#include "agv/action.hpp"
#include "agv/state_builder.hpp"
#include "agv/status.hpp"

namespace agv {

struct ShieldConfig {
  bool enabled = true;
  double max_deceleration = 0.5;  // [m/s^2]
  double latency = 0.1;           // [s]: one control period before braking starts
  double body_front = 0.3;        // [m] from o to the front face (L_r / 2)
  double body_width = 0.4;        // [m] W_r (swept_free_length)
  double sweep_margin = 0.01;     // [m] between the body's sweep and what it passes, at least
  double margin = 0.1;            // [m]
  bool motion_aware = true;
  double time_to_contact = 1.5;   // [s]
  double min_closing_speed = 0.3; // [m/s] of the return itself
  double ttc_half_angle = 0.7;    // [rad] either side of the heading
  double side_half_angle = 1.6;  // [rad] beside it, out to here (92 deg: people walk into the flank abeam): only returns approaching faster than side_min_closing
  double side_min_closing = 0.6;  // [m/s]: faster than an AGV at cruise (hold_min_closing's reasoning)
  // A stop for a return closing faster than hold_min_closing that is still
  // there at the next scan lasts at least closing_hold (agv::Planner):
  // faster than an AGV at cruise and than the noise of a range rate, so a
  // person walking in, who may close in one scan and not the next; a return
  // that flickers (a real scanner's dropouts) is gone at the next scan.
  double closing_hold = 1.0;      // [s]
  double hold_min_closing = 0.6;  // [m/s]
  // Where no tentacle is clear for the braking distance at the chosen speed,
  // slow down (after Nav2's collision monitor's slowdown) on the nearest that
  // is clear for it at a lower speed, no slower than slow_min_speed; else stop.
  bool slow_down = true;
  double slow_min_speed = 0.1;  // [m/s]
  // Where not even slow_min_speed stops in time on D_s, creep at
  // creep_speed on the nearest tentacle (the chosen one first) along which
  // the band the body's own sweep needs, creep_margin beyond it each side, is
  // clear for the braking distance at that speed: D_s is 0.05 m wider than
  // the body on each side, so a gap of 0.50-0.60 m (narrow-passage) leaves
  // it blocked unless the AGV is centred in it to a few cm (after the
  // speed-dependent protective fields of industrial safety scanners).
  bool creep = true;
  double creep_speed = 0.1;    // [m/s]
  double creep_margin = 0.02;  // [m] (the simulator's range noise: 0.01 m)

  // Every value within its bounds (agv/config_check.hpp), named if not.
  Status validate() const;

  // Free D_s length needed to stop in time from speed v.
  double braking_distance(double v) const {
    return body_front + margin + v * latency + v * v / (2.0 * max_deceleration);
  }
  // The highest speed whose braking distance fits in `free` metres of D_s
  // (braking_distance solved for v); 0 when not even standing fits.
  double speed_for(double free) const {
    const double room = free - body_front - margin;
    if (!(room > 0.0)) return 0.0;
    return max_deceleration * (std::sqrt(latency * latency + 2.0 * room / max_deceleration) - latency);
  }
};

// A return closing in on the AGV: its own speed towards it and its sector.
struct Closing {
  double speed = 0.0;  // [m/s]
  int sector = -1;
};

struct ShieldResult {
  bool intervened = false;
  bool closing = false;    // stopped for something moving towards the AGV
  int k = 0;               // the tentacle taken (of the action's family)
  double curvature = 0.0;
  double speed = 0.0;      // 0 when it stops
  Closing closing_return;  // with `closing`: the fastest such return (its own speed towards the AGV, its sector)
};

// Of the returns ahead that move towards the AGV (driving at `speed`) with
// less than cfg.time_to_contact seconds to go, the fastest: the
// motion-aware check (speed 0, sector -1 when there is none).
Closing closing_in(const ShieldConfig& cfg, const StateBuilder& builder, double speed);
inline bool something_closes_in(const ShieldConfig& cfg, const StateBuilder& builder, double speed) {
  return closing_in(cfg, builder, speed).sector >= 0;
}

// The free length along the tentacle of `curvature` the shield and recovery
// go by: D_s's, or where the body's own sweep on that arc comes within
// sweep_margin of D_s's sides, that of the band the sweep needs (the lesser).
// On an arc of radius R the front's outer corner runs hypot(R + W_r/2,
// body_front) - R from the arc: 0.262 m at R_min 0.5 m for the 0.6 x 0.4 m
// body, outside D_s's 0.25 m, so on the tightest tentacles a clear D_s alone
// let the corner touch what stood just beside it (README).
double swept_free_length(const ShieldConfig& cfg, const StateBuilder& builder, double curvature);
// The free length along the tentacle of `curvature` of the band the body's
// sweep needs, cfg.creep_margin beyond it each side (ShieldConfig::creep).
double creep_free_length(const ShieldConfig& cfg, const StateBuilder& builder, double curvature);

// `builder` holds the last scan and nearby edges (StateBuilder::build ran).
ShieldResult apply_shield(const ShieldConfig& cfg, const StateBuilder& builder, const Action& action);

}  // namespace agv
