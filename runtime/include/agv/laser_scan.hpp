#pragma once
// Planar laser scans. LaserConfig: the scanner a model's features are defined
// on (its "own" scanner, part of the state spec): `beams` ranges at evenly
// spaced angles in [angle_min, angle_max] of the scanner frame, which sits at
// `mount` (body frame) with yaw `mount_yaw`. LaserScan and ScannerInfo: any
// real scanner, as ROS's sensor_msgs/LaserScan describes it, resampled onto
// the model's scanner by agv/scan_resampler.hpp.
//
// Frames (REP 103): body x forward, y left, angles counter-clockwise from x,
// metres and radians.
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include "agv/status.hpp"
#include "agv/vec2.hpp"

namespace agv {

struct LaserConfig {
  double angle_min = -2.0 * M_PI / 3.0;  // -120 deg
  double angle_max = 2.0 * M_PI / 3.0;   // +120 deg
  int beams = 360;
  double range_min = 0.05;  // [m]
  double range_max = 8.0;   // [m]
  Vec2 mount{0.3, 0.0};     // front of the default 0.6 m body
  double mount_yaw = 0.0;
  // How the vehicle reads invalid beams (not a feature: outside the spec hash).
  double blind_share = 0.25;  // a sector with more invalid beams than this is blind

  Status validate() const;
  double angle(int i) const {
    return beams == 1 ? angle_min : angle_min + (angle_max - angle_min) * i / (beams - 1);
  }
};

// How a raw range reading is read. ROS convention: +inf means no return within
// range. NaN, negative or below range_min means the beam could not be trusted
// (REP 117: invalid, not an obstacle). An isolated invalid beam is dropped (a
// speck of dust must not stop the AGV); when more than `blind_share` of a
// sector's beams are invalid, the sector is blind and each of them is read as
// an obstacle at range_min (unknown is occupied), so a broken sensor makes the
// AGV cautious rather than blind.
//
// The limits as floats, so that a scan is read in float without a conversion
// per beam: for every float r, r >= lo exactly when r >= range_min (and hi
// likewise for range_max).
struct RangeLimits {
  float lo, hi;
  explicit RangeLimits(const LaserConfig& cfg) : lo(float_at_least(cfg.range_min)), hi(float_at_least(cfg.range_max)) {}
  bool unknown(float r) const { return !(r >= lo); }  // NaN too
  bool no_return(float r) const { return r >= hi; }   // of a reading that is not unknown

  // The least float >= v.
  static float float_at_least(double v) {
    const float f = static_cast<float>(v);
    return f < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
  }
};

// Where a real scanner sits on the body and what it measures: the fixed part
// of its sensor_msgs/LaserScan messages.
struct ScannerInfo {
  std::string name = "scan";       // for messages ("front", "rear")
  double x = 0.0, y = 0.0, yaw = 0.0;  // mount pose in the body frame [m, m, rad]
  double angle_min = 0.0;          // first beam, scanner frame [rad]
  double angle_increment = 0.0;    // between beams [rad], either sign, not 0
  int beams = 0;
  double range_min = 0.0, range_max = std::numeric_limits<double>::infinity();  // [m]

  Status validate() const;
  double angle(int i) const { return angle_min + angle_increment * i; }
};

// One message of such a scanner (sensor_msgs/LaserScan's variable part).
// Readings >= range_max or +inf: no return; NaN, -inf, < range_min: invalid.
struct LaserScan {
  double angle_min = 0.0, angle_increment = 0.0;  // must match its ScannerInfo
  std::span<const float> ranges;
  std::span<const float> intensities;  // optional; not used by the planner
  double stamp = -1.0;                 // [s], any monotonic clock; < 0: unknown
};

}  // namespace agv
