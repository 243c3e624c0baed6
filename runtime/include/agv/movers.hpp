#pragma once
// Things that move, from the laser alone (the clustering and nearest-
// neighbour association of laser-based people and object trackers): each
// scan's returns are cut into clusters (consecutive beams whose returns lie
// within `join` of each other); a cluster wider than `max_extent` from its
// first return to its last stands (a wall, a rack) and is dropped; each
// other one is matched to the previous scan's cluster whose centroid, taken
// into this frame by the AGV's own motion (StateBuilder::frame_change), lies
// nearest and within `gate`, and its velocity is the displacement per second,
// smoothed over the scans it has been matched in.
//
// The sectors' range rates (S_motion, the shield's closing speeds) say that
// something comes nearer; a mover's velocity says where it goes: an AGV
// coming the other way along the aisle is told from a cart or a person
// crossing (agv/give_way.hpp). A centroid is that of the visible side, which
// slides along the rim of something close that passes beside: velocities
// are trustworthy for what comes from ahead, less so for what passes.
//
// Real-time contract: construction allocates; update() allocates nothing.
#include <cstdint>
#include <span>
#include <vector>

#include "agv/state_builder.hpp"
#include "agv/status.hpp"
#include "agv/vec2.hpp"

namespace agv {

struct MoverConfig {
  double join = 0.2;        // [m] between consecutive returns of one cluster, at most
  double max_extent = 1.2;  // [m] from a cluster's first return to its last, at most: wider stands
  int min_points = 3;       // returns of a cluster, at least
  double gate = 0.3;        // [m] a centroid moves at most this far between two scans
  double smoothing = 0.5;   // the newest displacement's weight in the velocity (1: no smoothing)

  Status validate() const;  // every value within its bounds, named if not
};

struct Mover {
  Vec2 centroid;    // of its returns, body frame [m]
  Vec2 velocity;    // its own [m/s] (the AGV's motion taken out), body frame
  int matched = 0;  // scans in a row it was matched to the one before (0: new, velocity 0)
};

class MoverTracker {
 public:
  explicit MoverTracker(int beams);

  // After each StateBuilder::build: its returns (points_x/y: body frame, NaN
  // where none) and frame_change(). A change with dt = 0 (no usable previous
  // scan) starts every cluster new.
  void update(const MoverConfig& cfg, std::span<const float> xs, std::span<const float> ys, const FrameChange& change);
  std::span<const Mover> movers() const { return std::span(current_).first(count_); }

 private:
  void cluster(const MoverConfig& cfg, std::span<const float> xs, std::span<const float> ys);
  std::vector<Mover> current_, previous_;  // room for a cluster of every beam (no allocation)
  std::vector<std::uint8_t> breaks_;       // per beam: a run breaks before it (0 or 1; padded to whole words of 8)
  std::size_t count_ = 0, previous_count_ = 0;
};

}  // namespace agv
