#include "agv/rear_memory.hpp"

#include <algorithm>
#include <cmath>

#include "agv/config_check.hpp"

namespace agv {

Status RearMemoryConfig::validate() const {
  AGV_RETURN_IF_ERROR(check_in_range({{"back_up.memory.keep_for", keep_for, 0.0, 600.0},
                                      {"back_up.memory.period", period, 0.01, 60.0},
                                      {"back_up.memory.reach", reach, 0.0, 50.0},
                                      {"back_up.memory.trail_step", trail_step, 0.001, 10.0},
                                      {"back_up.memory.trail_poses", static_cast<double>(trail_poses), 1.0, 65536.0}}));
  return check_in_range("back_up.memory.keep_for / period (remembered scans)", keep_for / period, 0.0, 4096.0);
}

RearMemory::RearMemory(const RearMemoryConfig& cfg, int beams)
    : cfg_(cfg),
      beams_(std::max(0, beams)),
      trail_(static_cast<std::size_t>(std::max(1, cfg.trail_poses))),
      trail_stamp_(trail_.size(), -1.0) {
  const int frames = 1 + static_cast<int>(std::ceil(std::max(0.0, cfg.keep_for) / std::max(1e-3, cfg.period)));
  frames_.resize(static_cast<std::size_t>(frames));
  points_.resize(static_cast<std::size_t>(frames) * static_cast<std::size_t>(beams_));
}

void RearMemory::record(const Pose2& pose, std::span<const float> xs, std::span<const float> ys, double stamp) {
  const int cap = static_cast<int>(trail_.size());
  const int last = (trail_next_ + cap - 1) % cap;
  if (trail_count_ == 0 || norm(pose.position() - trail_[last].position()) >= cfg_.trail_step || stamp < trail_stamp_[last]) {
    trail_[trail_next_] = pose;
    trail_stamp_[trail_next_] = stamp;
    trail_next_ = (trail_next_ + 1) % cap;
    trail_count_ = std::min(cap, trail_count_ + 1);
  } else {
    trail_stamp_[last] = stamp;  // still there: the trail's newest pose stays fresh
  }
  if (last_frame_stamp_ >= 0.0 && stamp >= last_frame_stamp_ && stamp - last_frame_stamp_ < cfg_.period) return;
  last_frame_stamp_ = stamp;
  Frame& f = frames_[frame_next_];
  Vec2* out = points_.data() + static_cast<std::ptrdiff_t>(frame_next_) * beams_;
  f.stamp = stamp;
  f.count = 0;
  const std::size_t n = std::min({xs.size(), ys.size(), static_cast<std::size_t>(beams_)});
  const BodyFrame frame(pose);
  const double reach2 = cfg_.reach * cfg_.reach;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p{xs[i], ys[i]};
    if (!(norm2(p) <= reach2)) continue;  // far, or not a return (NaN)
    out[f.count++] = frame.world(p);
  }
  frame_next_ = (frame_next_ + 1) % static_cast<int>(frames_.size());
}

bool RearMemory::came_along(const Pose2& pose, Vec2 a, Vec2 b, const Box& body, double stamp) const {
  const int cap = static_cast<int>(trail_.size());
  const double length = norm(b - a);
  const int samples = 1 + static_cast<int>(std::ceil(length / std::max(1e-3, cfg_.trail_step)));
  for (int j = 0; j <= samples; ++j) {
    const Vec2 p = to_world(pose, a + (static_cast<double>(j) / samples) * (b - a));
    bool covered = false;
    for (int i = 0; i < trail_count_ && !covered; ++i) {
      const int at = (trail_next_ + cap - 1 - i) % cap;
      if (!remembered(trail_stamp_[at], stamp)) continue;
      covered = contains(body, to_body(trail_[at], p));
    }
    if (!covered) return false;
  }
  return true;
}

std::size_t RearMemory::returns_in(const Pose2& pose, const Box& box, double stamp, std::span<Vec2> out) const {
  const BodyFrame frame(pose);
  // The box's world-frame bounds first: comparisons reject most returns
  // before the rotation into the body frame.
  const Box world = outer_bounds(frame, box);
  std::size_t n = 0;
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    const Frame& f = frames_[k];
    if (f.stamp < 0.0 || !remembered(f.stamp, stamp)) continue;
    const Vec2* p = points_.data() + static_cast<std::ptrdiff_t>(k) * beams_;
    for (int i = 0; i < f.count && n < out.size(); ++i)
      if (contains(world, p[i]))
        if (const Vec2 q = frame.of(p[i]); contains(box, q)) out[n++] = q;
  }
  return n;
}

bool RearMemory::has_trail(const Pose2& pose, double reach, double stamp) const {
  for (int i = 0; i < trail_count_; ++i)
    if (remembered(trail_stamp_[i], stamp) && norm2(trail_[i].position() - pose.position()) >= reach * reach) return true;
  return false;
}

std::optional<Vec2> RearMemory::trail_behind(const Pose2& pose, double reach, double stamp) const {
  const int cap = static_cast<int>(trail_.size());
  const BodyFrame frame(pose);
  for (int i = 0; i < trail_count_; ++i) {
    const int at = (trail_next_ + cap - 1 - i) % cap;
    if (!remembered(trail_stamp_[at], stamp)) continue;
    const Vec2 p = frame.of(trail_[at].position());
    if (p.x < 0.0 && norm2(p) >= reach * reach) return p;
  }
  return std::nullopt;
}

}  // namespace agv
