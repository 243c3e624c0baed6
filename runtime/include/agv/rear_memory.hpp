#pragma once
// What lies behind the AGV, remembered: the laser sees 240 degrees ahead, so
// the ground behind a standing AGV is known only from the scans taken as it
// drove there. The memory keeps the AGV's own trail (where its body has
// been) and, every `period`, the returns near it, both in the world frame
// and for `keep_for` seconds, so that backing up (agv/back_up.hpp) goes only
// over ground the AGV came over and where nothing has been seen since.
//
// Real-time contract: construction allocates; record() and the queries do
// not. A full ring forgets its oldest entries first, which only shortens
// what the AGV may back over.
#include <optional>
#include <span>
#include <vector>

#include "agv/geometry.hpp"
#include "agv/status.hpp"
#include "agv/vec2.hpp"

namespace agv {

struct RearMemoryConfig {
  // [s] how long the trail and returns are remembered. Long enough for an
  // AGV that crept up to a blocked gap and waited there (recovery tries every
  // 2 s) still to know the way it came: at 8 s most of multi-agv's shut-in
  // AGVs had forgotten it and could not back out (README).
  double keep_for = 30.0;
  double period = 0.5;       // [s] between remembered scans
  double reach = 2.5;        // [m] returns farther than this from o are not remembered
  double trail_step = 0.05;  // [m] the trail keeps a pose each time the AGV has moved this far
  int trail_poses = 256;

  // Every value within its bounds, named if not; at most 4096 remembered
  // scans (keep_for / period), which the memory allocates up front.
  Status validate() const;
};

class RearMemory {
 public:
  // `beams`: returns per scan, at most.
  RearMemory(const RearMemoryConfig& cfg, int beams);

  // Once per decision: the pose, and the scan's returns in its body frame.
  void record(const Pose2& pose, std::span<const float> xs, std::span<const float> ys, double stamp);
  // Whether the AGV's centre line was inside the body-frame box `body` of
  // some remembered trail pose at every point of the segment from `a` to `b`
  // (body frame of `pose`), sampled every trail_step: it came that way.
  bool came_along(const Pose2& pose, Vec2 a, Vec2 b, const Box& body, double stamp) const;
  // The remembered returns in `box` (body frame of `pose`), into `out` in
  // that frame (as many as fit); how many were written.
  std::size_t returns_in(const Pose2& pose, const Box& box, double stamp, std::span<Vec2> out) const;
  // The newest trail position at least `reach` from the pose's and behind it
  // (x < 0 in its body frame), in that frame: where the AGV's centre was
  // `reach` back along the way it came, which need not be straight.
  std::optional<Vec2> trail_behind(const Pose2& pose, double reach, double stamp) const;
  // Whether any remembered trail position lies at least `reach` from the
  // pose's: the AGV has driven within keep_for (a cold start has not).
  bool has_trail(const Pose2& pose, double reach, double stamp) const;
  // Room for every remembered return (returns_in's `out`).
  std::size_t capacity() const { return points_.size(); }

 private:
  // Whether something stamped `seen` is still remembered at `stamp` (a clock
  // gone back forgets what lies ahead of it).
  bool remembered(double seen, double stamp) const { return seen <= stamp && stamp - seen <= cfg_.keep_for; }
  struct Frame {
    double stamp = -1.0;
    int count = 0;
  };
  RearMemoryConfig cfg_;
  int beams_ = 0;
  std::vector<Pose2> trail_;
  std::vector<double> trail_stamp_;
  int trail_next_ = 0, trail_count_ = 0;
  std::vector<Vec2> points_;  // frames x beams, world frame
  std::vector<Frame> frames_;
  int frame_next_ = 0;
  double last_frame_stamp_ = -1.0;
};

}  // namespace agv
