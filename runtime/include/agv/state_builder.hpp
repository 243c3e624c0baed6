#pragma once
// Builds the state vector S (see state_spec.hpp) from what the vehicle knows:
// a laser scan, its pose and speed, and the global path with its aisle.
//
// Real-time contract: construction allocates; build() allocates nothing
// once prepare(path) has been called for the path (or a larger one).
#include <limits>
#include <span>
#include <vector>

#include "agv/global_path.hpp"
#include "agv/lane_returns.hpp"
#include "agv/state_spec.hpp"

namespace agv {

inline constexpr double kUnknownYawRate = std::numeric_limits<double>::quiet_NaN();

struct Observation {
  std::span<const float> ranges;  // spec.laser.beams readings
  Pose2 pose;                     // world frame
  double speed = 0.0;             // [m/s]
  const GlobalPath* path = nullptr;
  double goal_s = -1.0;           // arc length of the local goal; < 0: the path end
  double stamp = -1.0;            // [s] when the scan was taken, any monotonic clock; < 0: unknown
  // [rad/s] the measured turn rate, counter-clockwise (odometry); NaN:
  // unknown. Used where the pose's change does not follow the motion (a
  // pose held fixed with the path in the body frame): the closing speeds
  // then take the turn out from it.
  double yaw_rate = kUnknownYawRate;
};

// How the previous scan's body frame lies in the last one's: a point p of
// the previous body frame is at R(c, s) p + shift now, had it stood.
// dt = 0: the last build had no usable previous scan (none, a stamp gap).
struct FrameChange {
  float c = 1.0f, s = 0.0f;
  Vec2 shift;
  float dt = 0.0f;  // [s] between the two scans
  Vec2 rotate(Vec2 v) const { return {c * v.x - s * v.y, s * v.x + c * v.y}; }  // a direction of the previous frame
  Vec2 apply(Vec2 p) const { return shift + rotate(p); }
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
  std::span<const float> points_x() const { return std::span(xs_).first(spec_.laser.beams); }  // laser returns, body frame
  std::span<const float> points_y() const { return std::span(ys_).first(spec_.laser.beams); }
  const PathProjection& projection() const { return projection_; }
  // How fast each sector's nearest laser return closed in between the last
  // two scans [m/s], positive = closer, with the AGV's own motion (the pose
  // change) taken out (for the shield's time to contact); 0 without a usable
  // previous scan. A pose whose change disagrees with the speed (held fixed,
  // or jumping) is not used: the AGV is then taken to move on an arc at its
  // speed and yaw rate (straight on when the yaw rate is unknown).
  std::span<const float> sector_closing() const { return closing_; }
  // How fast each closing sector's nearest laser return itself came towards
  // the scanner [m/s], at most sector_closing (0 where the sector does not
  // close, or where that return lies farther than 0.15 m from every return
  // of the previous scan: a part not seen before, told by the next scan):
  // matched to the previous scan's return nearest to it, so something moving
  // across the line of sight (an AGV passing beside) does not read as coming
  // at the AGV, as it does in sector_closing when it steps in front of a
  // farther background (which is what a person stepping out from behind a
  // wall does too: the shield watches ahead with sector_closing, beside with
  // this). Worked out when asked (a few dozen returns), for sector k.
  float sector_approach(int k) const;
  // Whether the last closing speeds took the AGV's turn out too (its pose
  // changed as its speed says, or its yaw rate was given), not only its speed.
  bool own_motion_exact() const { return own_motion_exact_; }
  // The AGV's own motion between the last two scans, as the closing speeds took it out.
  FrameChange frame_change() const;
  std::span<const float> sector_range() const { return range_; }  // [m] the last scan's sector minima
  int blind_sectors() const { return blind_sectors_; }  // sectors the last scan could not see (laser_scan.hpp)
  double sector_angle(int k) const { return sector_angle_[k]; }  // centre of sector k, body frame [rad]
  // Forgets the previous scan (S_motion and closing speeds start from 0).
  void reset_history() { have_previous_ = false; }
  // Whether the lane's edges are written into the scan (agv/lane_returns.hpp;
  // on by default: the model was trained with them in view).
  void set_lane_returns(bool on) { lane_returns_ = on; }
  // Free lengths of D_s and D_b along any curvature against the last scan
  // and the nearby aisle edges.
  ZoneFreeLengths free_lengths_for(double curvature) const;
  // The free length of another band in place of D_s (the shield's for the body's sweep).
  double free_length_for(double curvature, const Band& band) const;

 private:
  void scan_to_points(std::span<const float> ranges, std::span<float> sector_min);
  std::vector<float> reference_reach() const;
  void find_point_runs();
  void update_reference_free_lengths();  // contact_keys_ and reference_lengths_ from the last scan
  void collect_near_edges(const GlobalPath& path, const BodyFrame& frame);

  StateSpec spec_;
  TentacleZones reference_zones_;           // the reference tentacles' (eq. 2) curvatures and zones D_s and D_b
  // Per reference tentacle and sector: how far from the scanner D_b reaches
  // along the sector's beams [m] (-inf: not at all), so that the zones' point
  // pass skips sectors whose nearest return is farther (most, in an aisle).
  std::vector<float> reference_reach_;
  // Per reference tentacle, the parts of the last scan the point pass looks
  // at (at most runs_per_tentacle_ each) and how many there are.
  std::vector<PointRun> point_runs_;
  std::vector<int> point_run_count_;
  int runs_per_tentacle_ = 0;
  // Per reference tentacle, both zones' first contacts in the last scan and
  // their free lengths (before any build: clear).
  std::vector<ZoneContactKeys> contact_keys_;
  std::vector<ZoneFreeLengths> reference_lengths_;
  std::vector<float> beam_cos_, beam_sin_;  // beam directions, body frame
  std::vector<int> sector_beams_;           // beams per sector (beam i is in sector i * sectors / beams)
  std::vector<int> sector_of_beam_;         // that sector, per beam
  std::vector<std::size_t> sector_first_;   // each sector's first beam, and the beam count last
  std::vector<double> sector_angle_;        // each sector's centre beam direction
  std::vector<float> xs_, ys_;             // NaN-padded to whole vectors of 8
  std::vector<Segment> near_edges_;         // body frame, within a zone's reach
  std::vector<Segment> lane_edges_;         // body frame, within the laser's range
  std::vector<SectorWedge> wedges_;         // each sector's field of view
  bool lane_returns_ = true;
  std::vector<std::uint32_t> edge_ids_;     // GlobalPath::edges_near's answer
  PathProjection projection_;
  // History for S_motion and the closing speeds (fixed size: no allocation).
  std::vector<float> previous_, range_, closing_;
  std::vector<float> laser_min_, predicted_;          // [m] per sector: this scan's laser minima, the previous scan's moved here
  std::vector<float> previous_xs_, previous_ys_;      // the previous scan's returns, its body frame
  std::vector<float> compared_xs_, compared_ys_;      // the scan the last build's closing speeds compared with
  std::vector<int> moved_beam_;                       // per previous return: the beam it lies on now, -1: none
  std::vector<float> moved_dist2_;                    // and its squared distance from the scanner now
  struct {
    float c = 1.0f, s = 0.0f, tx = 0.0f, ty = 0.0f, dt = 0.0f;  // how the last closing speeds took the previous returns into this frame
  } moved_;
  Pose2 previous_pose_;
  bool own_motion_exact_ = false;
  int blind_sectors_ = 0;
  double previous_stamp_ = 0.0;
  bool have_previous_ = false;
  void update_motion(const Observation& obs, const BodyFrame& frame, std::span<const float> sector_min, std::span<float> state);
  void update_closing(const Observation& obs, const BodyFrame& frame, double dt);
};

}  // namespace agv
