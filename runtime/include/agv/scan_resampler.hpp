#pragma once
// Any scanners' scans as the model's own scanner would have seen them.
//
// A model's features are defined on one scanner (StateSpec::laser: 360 beams
// over +-120 deg, 0.3 m ahead, for the shipped model). A vehicle carries
// others: a SICK S300 (541 beams, 270 deg), a Hokuyo UTM-30LX (1081), an
// RPLIDAR (360 deg from -pi), mounted elsewhere, rotated, front and rear.
// Each return is taken into the body frame through its scanner's mount, seen
// from the model's scanner, and written into every model beam its angular
// footprint covers (the nearest return wins), as pointcloud_to_laserscan
// does. Model beams no scanner covers are unseen: read as unknown (invalid,
// so a sector of them is blind and occupied) or, if configured, as free.
//
// Real-time contract: create() allocates; resample() allocates nothing.
#include <span>
#include <string>
#include <vector>

#include "agv/laser_scan.hpp"
#include "agv/status.hpp"

namespace agv {

enum class UnseenRule { occupied, free };

class ScanResampler {
 public:
  static Result<ScanResampler> create(const LaserConfig& model_laser, std::vector<ScannerInfo> scanners,
                                      UnseenRule unseen = UnseenRule::occupied);

  const std::vector<ScannerInfo>& scanners() const { return scanners_; }
  // Model beams that no scanner sees (at 1 m and at range_max along the beam).
  std::span<const int> unseen_beams() const { return unseen_; }
  // One scan per scanner, in scanners() order, into `out` (model_laser.beams
  // ranges, the runtime's convention: +inf no return, NaN unknown).
  Status resample(std::span<const LaserScan> scans, std::span<float> out) const;

 private:
  ScanResampler() = default;
  // The model beams that the angles [lo, hi] (model scanner frame) cover.
  void cover(double lo, double hi, float range, std::span<float> out) const;

  LaserConfig model_;
  double step_ = 1.0;  // between the model's beams [rad]
  std::vector<ScannerInfo> scanners_;
  std::vector<std::vector<float>> cos_, sin_;  // per scanner, per beam: direction in the body frame
  std::vector<int> unseen_;
  UnseenRule rule_ = UnseenRule::occupied;
};

}  // namespace agv
