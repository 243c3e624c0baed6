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

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// Calls f(i) for every beam i whose angle, measured from angle_min, lies in
// the window [start, start + sweep] (start in [0, 2 pi), sweep in [0, 2 pi]);
// the window may wrap past 2 pi. One beam of margin on each side absorbs
// rounding, so a shape is never missed.
template <typename F>
void for_beams_in_window(double start, double sweep, double step, int beams, F&& f) {
  auto run = [&](double from, double to) {
    const int lo = std::max(0, static_cast<int>(std::floor(from / step)) - 1);
    const int hi = std::min(beams - 1, static_cast<int>(std::ceil(to / step)) + 1);
    for (int i = lo; i <= hi; ++i) f(i);
  };
  const double end = start + sweep;
  if (end <= kTwoPi) {
    run(start, end);
  } else {
    run(start, kTwoPi);
    run(0.0, end - kTwoPi);
  }
}

}  // namespace

void LaserScanner::scan(const Pose2& body_pose, std::span<const Circle> circles,
                        std::span<const Segment> segments, Rng* rng, std::span<float> out) const {
  const Vec2 origin = to_world(body_pose, cfg_.mount);
  const double c = std::cos(body_pose.theta), s = std::sin(body_pose.theta);
  const int beams = cfg_.beams;
  const double step = beams > 1 ? (cfg_.angle_max - cfg_.angle_min) / (beams - 1) : kTwoPi;
  const double frame = body_pose.theta + cfg_.mount_yaw + cfg_.angle_min;  // world angle of beam 0
  // Angle of a world direction measured from beam 0, in [0, 2 pi).
  auto relative = [&](Vec2 v) {
    double a = std::fmod(std::atan2(v.y, v.x) - frame, kTwoPi);
    return a < 0 ? a + kTwoPi : a;
  };
  auto dir = [&](int i) { return Vec2{c * cos_[i] - s * sin_[i], s * cos_[i] + c * sin_[i]}; };

  // Nearest hit per beam, starting at the maximum range. Each shape is cast
  // only against the beams inside its angular window as seen from the
  // scanner, so the cost grows with what is seen, not beams x shapes.
  std::span<float> best = out;
  std::fill(best.begin(), best.end(), static_cast<float>(cfg_.range_max));
  auto keep = [&](int i, std::optional<double> t) {
    if (t && *t < best[i]) best[i] = static_cast<float>(*t);
  };
  for (const Segment& seg : segments) {
    if (distance_to_segment(origin, seg) > cfg_.range_max) continue;
    const Vec2 a = seg.a - origin, b = seg.b - origin;
    const double turn = std::atan2(cross(a, b), dot(a, b));  // signed angle from a to b, |turn| < pi
    if (std::abs(cross(a, b)) < 1e-12) {
      for (int i = 0; i < beams; ++i) keep(i, ray_segment(origin, dir(i), seg));  // on the line of sight
      continue;
    }
    const double start = turn >= 0 ? relative(a) : relative(b);
    for_beams_in_window(start, std::abs(turn), step, beams, [&](int i) { keep(i, ray_segment(origin, dir(i), seg)); });
  }
  for (const Circle& circle : circles) {
    const Vec2 rel = circle.center - origin;
    const double dist = norm(rel);
    if (dist - circle.radius > cfg_.range_max) continue;
    if (dist <= circle.radius) {  // the scanner is inside: every beam hits at once
      std::fill(best.begin(), best.end(), 0.0f);
      continue;
    }
    const double half = std::asin(circle.radius / dist);
    double start = relative(rel) - half;
    if (start < 0) start += kTwoPi;
    for_beams_in_window(start, 2.0 * half, step, beams, [&](int i) { keep(i, ray_circle(origin, dir(i), circle)); });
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
