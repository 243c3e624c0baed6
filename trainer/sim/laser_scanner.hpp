#pragma once
// A simulated 2D laser scanner: exact ray casts against round obstacles,
// segments (aisle edges, other AGVs' sides), plus range noise. Output follows
// the runtime's convention (laser_scan.hpp): +inf for no return.
#include <span>
#include <vector>

#include "agv/geometry.hpp"
#include "agv/laser_scan.hpp"
#include "sim/rng.hpp"

namespace agv::sim {

class LaserScanner {
 public:
  LaserScanner(const LaserConfig& cfg, double range_noise);

  const LaserConfig& config() const { return cfg_; }
  // `out` holds cfg.beams ranges. `rng` may be null for a noise-free scan.
  void scan(const Pose2& body_pose, std::span<const Circle> circles, std::span<const Segment> segments,
            Rng* rng, std::span<float> out) const;

 private:
  LaserConfig cfg_;
  double noise_;
  std::vector<double> cos_, sin_;  // beam directions in the body frame
};

}  // namespace agv::sim
