#include "agv/safety_shield.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace agv {

bool something_closes_in(const ShieldConfig& cfg, const StateBuilder& builder, double speed) {
  const auto closing = builder.sector_closing();
  const auto range = builder.sector_range();
  for (std::size_t k = 0; k < closing.size(); ++k) {
    const double a = builder.sector_angle(static_cast<int>(k));
    if (std::abs(a) > cfg.ttc_half_angle || closing[k] < cfg.min_closing_speed) continue;
    const double gap = range[k] - cfg.body_front;
    if (gap / (closing[k] + std::max(0.0, speed * std::cos(a))) < cfg.time_to_contact) return true;
  }
  return false;
}

ShieldResult apply_shield(const ShieldConfig& cfg, const StateBuilder& builder, const Action& action) {
  ShieldResult r{false, false, action.k, action.curvature, action.speed};
  if (!cfg.enabled || action.stop) return r;
  if (cfg.motion_aware && something_closes_in(cfg, builder, action.speed)) {
    r.intervened = r.closing = true;
    r.speed = 0.0;
    return r;
  }
  const Band& ds = builder.spec().zones.collision;
  const double needed = std::min(cfg.braking_distance(action.speed), ds.length);
  if (builder.free_lengths_for(action.curvature).collision >= needed) return r;

  r.intervened = true;
  const TentacleFamily& fam = action.family;
  std::array<double, 256> free{};  // n <= 255 (TentacleFamily::validate)
  for (int k = 0; k < fam.n; ++k) free[k] = builder.free_lengths_for(fam.curvature(k)).collision;
  // Two passes: fully clear first, then clear for the braking distance.
  for (const double threshold : {ds.length, needed}) {
    int best = -1;
    double best_gap = std::numeric_limits<double>::infinity();
    for (int k = 0; k < fam.n; ++k) {
      const double gap = std::abs(fam.curvature(k) - action.curvature);
      if (free[k] >= threshold && gap < best_gap) best = k, best_gap = gap;
    }
    if (best >= 0) {
      r.k = best;
      r.curvature = fam.curvature(best);
      return r;
    }
  }
  r.speed = 0.0;  // nothing is safe: stop on the chosen tentacle
  return r;
}

}  // namespace agv
