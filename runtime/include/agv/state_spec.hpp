#pragma once
// The state S = [S_obs, S_o, S_edge, xi_target] of the paper's section 3.1,
// laid out as a flat float vector. The spec is versioned; its hash (FNV-1a 64
// over a canonical description) travels with every model, so a runtime never
// feeds a network a state it was not trained on.
//
// Layout (all features normalized to roughly [-1, 1] or [0, 1]):
//   S_obs     sectors      minimum range per angular sector / range_max
//             n            free length of D_s per reference tentacle / L_D
//             n            free length of D_b per reference tentacle / L_b
//   S_o       4            speed / speed_max, sin and cos of the heading error,
//                          lateral offset / (aisle_width / 2)
//   S_edge    2            distance to the left and right edge / aisle_width
//   xi_target 4            target point p_target and the next path point
//                          p'_target in the body frame / lookahead
//   S_motion  sectors      (version 2 only) the rate of change of each sector
//                          minimum between the last two scans / rate_scale,
//                          in [-2, 2]: negative when something closes in.
//                          0 after a gap in time (max_gap) and on the first
//                          scan. Version 1 has no S_motion: a v1 model sees
//                          one scan, so it cannot tell a moving thing from a
//                          standing one.
// p_target is the path point `lookahead` ahead of the AGV's projection
// (capped at the local goal), p'_target `next_gap` beyond it.
#include <cstdint>
#include <optional>
#include <string>

#include "agv/laser_scan.hpp"
#include "agv/tentacles.hpp"
#include "agv/zones.hpp"

namespace agv {

struct StateSpec {
  static constexpr int kLatestVersion = 2;

  int version = 1;          // 1 or 2 (adds S_motion)
  LaserConfig laser;
  int sectors = 12;
  TentacleFamily tentacles{0.5, 1.6, 15};  // reference family for the free-length features
  ZoneConfig zones;
  double speed_max = 0.5;   // [m/s]
  double lookahead = 1.5;   // [m]
  double next_gap = 0.5;    // [m]
  double rate_scale = 2.0;  // [m/s] S_motion normalization (v2)
  double max_gap = 0.5;     // [s] a longer time between scans resets S_motion (v2)

  Status validate() const;
  int size() const { return motion_offset() + (version >= 2 ? sectors : 0); }
  // The sector that beam i of `laser` falls in: beams split into `sectors` runs of consecutive beams.
  int sector_of(int beam) const { return static_cast<int>(static_cast<long>(beam) * sectors / laser.beams); }
  int free_length_offset() const { return sectors; }
  int ego_offset() const { return sectors + 2 * tentacles.n; }
  int motion_offset() const { return ego_offset() + 4 + 2 + 4; }
  // The same sensor, zones and tentacles with another version's features.
  StateSpec with_version(int v) const {
    StateSpec s = *this;
    s.version = v;
    return s;
  }
  // The version of this spec whose hash_to_hex(hash()) is `hash_hex`, if any:
  // a model declares its spec by hash, a vehicle knows its sensor and zones.
  std::optional<StateSpec> version_with_hash(const std::string& hash_hex) const;
  // Canonical one-line description; the hash is taken over it.
  std::string describe() const;
  std::uint64_t hash() const;
};

// Hex form used in model metadata ("0x" + 16 digits).
std::string hash_to_hex(std::uint64_t h);

}  // namespace agv
