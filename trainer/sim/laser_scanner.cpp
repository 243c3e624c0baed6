#include "sim/laser_scanner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace agv::sim {

LaserScanner::LaserScanner(const LaserConfig& cfg, double range_noise) : cfg_(cfg), noise_(range_noise) {
  cos_.resize(cfg.beams);
  sin_.resize(cfg.beams);
  for (int i = 0; i < cfg.beams; ++i) {
    const double a = cfg.mount_yaw + cfg.angle(i);
    cos_[i] = std::cos(a);
    sin_[i] = std::sin(a);
  }
}

void LaserScanner::scan(const Pose2& body_pose, std::span<const Circle> circles,
                        std::span<const Segment> segments, Rng* rng, std::span<float> out) const {
  const Vec2 origin = to_world(body_pose, cfg_.mount);
  const double c = std::cos(body_pose.theta), s = std::sin(body_pose.theta);
  const int beams = cfg_.beams;
  // Nearest hit per beam, starting at the maximum range.
  std::span<float> best = out;
  std::fill(best.begin(), best.end(), static_cast<float>(cfg_.range_max));
  auto dir = [&](int i) { return Vec2{c * cos_[i] - s * sin_[i], s * cos_[i] + c * sin_[i]}; };

  for (int i = 0; i < beams; ++i) {
    const Vec2 d = dir(i);
    for (const Segment& seg : segments)
      if (auto t = ray_segment(origin, d, seg); t && *t < best[i]) best[i] = static_cast<float>(*t);
  }
  // A circle can only be hit by beams within its angular half-width
  // asin(r / distance) of its bearing: test those alone.
  const double beam_step = beams > 1 ? (cfg_.angle_max - cfg_.angle_min) / (beams - 1) : 1.0;
  for (const Circle& circle : circles) {
    const Vec2 rel = circle.center - origin;
    const double dist = norm(rel);
    if (dist - circle.radius > cfg_.range_max) continue;
    int lo = 0, hi = beams - 1;
    if (dist > circle.radius && beams > 1) {
      // Bearing relative to angle_min, in [0, 2 pi); beams cover [0, span].
      double bearing = wrap_angle(std::atan2(rel.y, rel.x) - body_pose.theta - cfg_.mount_yaw) - cfg_.angle_min;
      if (bearing < 0) bearing += 2.0 * M_PI;
      const double half = std::asin(circle.radius / dist);
      const double first = bearing - half, last = bearing + half;
      const double span = cfg_.angle_max - cfg_.angle_min;
      if (first >= 0 && last <= span) {
        lo = std::max(0, static_cast<int>(std::floor(first / beam_step)));
        hi = std::min(beams - 1, static_cast<int>(std::ceil(last / beam_step)));
      } else if (first > span && last < 2.0 * M_PI) {
        continue;  // wholly outside the field of view
      }  // else the window wraps around angle_min: test every beam
    }
    for (int i = lo; i <= hi; ++i)
      if (auto t = ray_circle(origin, dir(i), circle); t && *t < best[i]) best[i] = static_cast<float>(*t);
  }

  for (int i = 0; i < beams; ++i) {
    double r = best[i];
    if (r >= cfg_.range_max) {
      out[i] = std::numeric_limits<float>::infinity();
      continue;
    }
    if (rng && noise_ > 0) r += noise_ * rng->fast_normal();
    out[i] = static_cast<float>(std::clamp(r, cfg_.range_min, cfg_.range_max * (1.0 - 1e-6)));
  }
}

}  // namespace agv::sim
