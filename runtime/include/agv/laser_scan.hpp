#pragma once
// A planar laser scan as vehicle software receives it (ROS LaserScan-like):
// `beams` ranges at evenly spaced angles in [angle_min, angle_max] of the
// scanner frame, which sits at `mount` (body frame) with yaw `mount_yaw`.
#include <cmath>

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
enum class BeamReading { hit, no_return, unknown };

inline BeamReading classify_range(float r, const LaserConfig& cfg) {
  if (std::isnan(r) || r < cfg.range_min) return BeamReading::unknown;
  if (r >= cfg.range_max) return BeamReading::no_return;
  return BeamReading::hit;
}

}  // namespace agv
