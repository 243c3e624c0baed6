#pragma once
// Builds the state vector S (see state_spec.hpp) from what the vehicle knows:
// a laser scan, its pose and speed, and the global path with its aisle.
//
// Real-time contract: construction allocates; build() allocates nothing
// once prepare(path) has been called for the path (or a larger one).
#include <span>
#include <vector>

#include "agv/global_path.hpp"
#include "agv/state_spec.hpp"

namespace agv {

struct Observation {
  std::span<const float> ranges;  // spec.laser.beams readings
  Pose2 pose;                     // world frame
  double speed = 0.0;             // [m/s]
  const GlobalPath* path = nullptr;
  double goal_s = -1.0;           // arc length of the local goal; < 0: the path end
};

class StateBuilder {
 public:
  explicit StateBuilder(const StateSpec& spec);

  const StateSpec& spec() const { return spec_; }
  // Reserves room for the edges of `path` so that build() never allocates.
  void prepare(const GlobalPath& path);
  // Writes spec().size() floats into `state`.
  Status build(const Observation& obs, std::span<float> state);

  // Results of the last build(), for the safety shield and for drawing.
  std::span<const float> points_x() const { return xs_; }  // laser returns, body frame
  std::span<const float> points_y() const { return ys_; }
  const PathProjection& projection() const { return projection_; }
  // Free lengths of D_s and D_b along any curvature against the last scan
  // and the nearby aisle edges.
  ZoneFreeLengths free_lengths_for(double curvature) const;

 private:
  void scan_to_points(std::span<const float> ranges, std::span<float> sector_min);
  void collect_near_edges(const GlobalPath& path, const Pose2& pose);

  StateSpec spec_;
  std::vector<float> beam_cos_, beam_sin_;  // beam directions, body frame
  std::vector<float> xs_, ys_;
  std::vector<Segment> near_edges_;         // body frame
  PathProjection projection_;
};

}  // namespace agv
