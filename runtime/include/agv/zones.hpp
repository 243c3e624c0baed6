#pragma once
// The zones swept along a tentacle (the paper's Fig. 1 and section 2.2):
// the collision zone D_s (width W_s, length L_D) and the warning zone D_b
// (wider and longer). A zone is a band of constant width centred on the
// tentacle's arc, starting at the AGV's centre o, heading along body +x.
//
// For each zone we compute the *free length*: the arc length s at which the
// band swept over [0, s] first touches an obstacle, an edge or a scan point.
// The result is exact (no sampling) and lies in [0, length]; a value equal to
// `length` means the zone is clear.
#include <cstddef>
#include <memory>
#include <span>

#include "agv/geometry.hpp"
#include "agv/status.hpp"

namespace agv {

struct Band {
  double width = 0.5;   // full width across the arc [m]
  double length = 1.5;  // arc length along the tentacle [m]
};

struct ZoneConfig {
  Band collision{0.5, 1.5};  // D_s: W_s slightly above the body width W_r
  Band warning{0.8, 3.0};    // D_b: 0.8 m x 2 L_D

  Status validate() const;
};

// `curvature` is the tentacle's signed curvature (body frame); all geometry in
// the body frame of the AGV (origin o, x forward, y left).
double free_length(double curvature, const Band& band, const Circle& obstacle);
double free_length(double curvature, const Band& band, const Segment& edge);

// Free lengths of both zones against a cloud of points (the laser returns),
// given as parallel coordinate arrays in the body frame, and segments (the
// aisle edges nearby): the least of free_length over all of them. Vectorized
// over the points, allocates nothing; non-finite coordinates are never inside
// a band.
struct ZoneFreeLengths {
  double collision = 0.0;
  double warning = 0.0;
};
ZoneFreeLengths free_lengths(double curvature, const ZoneConfig& zones, std::span<const float> xs, std::span<const float> ys,
                             std::span<const Segment> edges = {});

// A run [first, end) of a point cloud's indices.
struct PointRun {
  std::size_t first = 0, end = 0;
};

// The same over the listed runs of the cloud only: for a caller that has
// shown the other points lie beyond both zones' reach (StateBuilder skips
// the sectors whose nearest return is farther than farthest_along_ray on
// each of their beams).
ZoneFreeLengths free_lengths(double curvature, const ZoneConfig& zones, std::span<const float> xs, std::span<const float> ys,
                             std::span<const PointRun> runs, std::span<const Segment> edges);

// free_lengths in two steps, for a caller with many tentacles: first each
// zone's first contact as a key that orders contacts along its band (the x
// of the contact on a straight band, a pseudo-angle around the turn centre
// on an arc; +inf: no contact), then all tentacles' keys turned into lengths
// in one pass (the arc tangents that takes vectorize over the tentacles).
// free_lengths(...) equals free_lengths_from_keys of zone_contact_keys(...).
struct ZoneContactKeys {
  double collision = 0.0;
  double warning = 0.0;
};
ZoneContactKeys zone_contact_keys(double curvature, const ZoneConfig& zones, std::span<const float> xs, std::span<const float> ys,
                                  std::span<const PointRun> runs, std::span<const Segment> edges);
// Lowers keys[i], of the tentacle with curvatures[i], to its first contacts
// with the edges too: zone_contact_keys' part for the edges, for many
// tentacles at once (the exact tests vectorize over the tentacles).
void add_edge_contacts(std::span<const double> curvatures, const ZoneConfig& zones, std::span<const Segment> edges,
                       std::span<ZoneContactKeys> keys);
// The zones of a fixed family of tentacles (StateBuilder's reference ones),
// with what the keys take that depends only on the curvatures and the zones
// worked out once, not at every decision: point_keys(t, ...) equals
// zone_contact_keys(curvatures[t], zones, xs, ys, runs, {}), and
// add_edge_contacts(edges, keys) equals the free function's for the family.
// Construction allocates; the calls do not. Copies share the constants.
class TentacleZones {
 public:
  TentacleZones(std::span<const double> curvatures, const ZoneConfig& zones);
  std::size_t size() const;
  std::span<const double> curvatures() const;
  ZoneContactKeys point_keys(std::size_t t, std::span<const float> xs, std::span<const float> ys, std::span<const PointRun> runs) const;
  void add_edge_contacts(std::span<const Segment> edges, std::span<ZoneContactKeys> keys) const;  // keys.size() == size()

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

// lengths[i] from keys[i] of the tentacle with curvatures[i] (the three
// spans have one size).
void free_lengths_from_keys(std::span<const double> curvatures, const ZoneConfig& zones, std::span<const ZoneContactKeys> keys,
                            std::span<ZoneFreeLengths> lengths);

// How far along the ray origin + t * direction (t >= 0, |direction| = 1, body
// frame) the band of the tentacle with `curvature` reaches: the largest t
// whose point lies in the band (its piece of annulus, or its rectangle when
// straight), -inf when the ray misses it. A return farther along its beam
// than this lies in neither zone (D_s is inside D_b).
double farthest_along_ray(double curvature, const Band& band, Vec2 origin, Vec2 direction);

inline bool hits(double free, const Band& band) { return free < band.length; }

}  // namespace agv
