#include "agv/recovery.hpp"

#include <cmath>
#include <limits>

#include "agv/config_check.hpp"

namespace agv {

Status RecoveryConfig::validate() const {
  return check_in_range({{"recovery.stuck_after", stuck_after, 0.0, 3600.0},
                         {"recovery.drive_time", drive_time, 0.0, 3600.0},
                         {"recovery.speed", speed, 0.01, 2.0},
                         {"recovery.progress_radius", progress_radius, 0.0, 10.0},
                         {"recovery.no_progress_after", no_progress_after, 0.1, 3600.0}});
}

namespace {

// End of the arc of `curvature` and `length` from o along x (body frame).
Vec2 arc_end(double curvature, double length) {
  if (std::abs(curvature) < 1e-9) return {length, 0.0};
  const double a = curvature * length;
  return {std::sin(a) / curvature, (1.0 - std::cos(a)) / curvature};
}

// The tentacle whose D_s ends nearest `target`, of those whose D_s is clear
// along its whole length, else of those clear for the braking distance.
std::optional<RecoveryMove> best_clear(const RecoveryConfig& cfg, const ShieldConfig& shield, const StateBuilder& builder,
                                       const TentacleFamily& family, Vec2 target) {
  const double braking = shield.braking_distance(cfg.speed);
  const double length = builder.spec().zones.collision.length;
  for (const double needed : {length, std::min(length, braking)}) {
    std::optional<RecoveryMove> best;
    double best_d = std::numeric_limits<double>::infinity();
    for (int k = 0; k < family.n; ++k) {
      const double c = family.curvature(k);
      if (swept_free_length(shield, builder, c) < needed) continue;
      const double d = norm(arc_end(c, std::min(length, norm(target))) - target);
      if (d < best_d) best_d = d, best = RecoveryMove{k, c, cfg.speed};
    }
    if (best) return best;
  }
  return std::nullopt;
}

}  // namespace

void Recovery::Stall::track(bool moving, Vec2 position, double stamp, double radius) {
  if (!moving) since = -1.0;
  else if (since < 0.0 || norm(position - from) > radius) from = position, since = stamp;
}

bool Recovery::held(const RecoveryConfig& cfg, bool driving, Vec2 position, double stamp) {
  driving_.track(cfg.enabled && cfg.check_progress && driving, position, stamp, cfg.progress_radius);
  return driving_.since >= 0.0 && stamp - driving_.since >= cfg.stuck_after;
}

void Recovery::commanded(const RecoveryConfig& cfg, bool driven, Vec2 position, double stamp) {
  recovery_.track(cfg.check_progress && driven, position, stamp, cfg.progress_radius);
}

RecoveryStep Recovery::step(const RecoveryConfig& cfg, const ShieldConfig& shield, bool standing, bool held, double stamp,
                            const StateBuilder& builder, const TentacleFamily& family, Vec2 target) {
  if (!cfg.enabled || !standing) {
    reset();  // the policy drives (or waits for something moving): its turn
    return {};
  }
  const bool recovering = recovering_until_ >= 0.0 && stamp < recovering_until_;
  if (recovering && recovery_.since >= 0.0 && stamp - recovery_.since >= cfg.no_progress_after) {  // held where it is: shut
    reset();
    return {std::nullopt, true};
  }
  if (!recovering) {
    if (recovering_until_ >= 0.0 || standing_since_ < 0.0) {  // a recovery ended, or the AGV just stopped
      recovering_until_ = -1.0;
      standing_since_ = held ? driving_.since : stamp;  // held: it has stood since its last progress
    }
    if (stamp - standing_since_ < cfg.stuck_after) return {};
  }
  auto move = best_clear(cfg, shield, builder, family, target);
  if (!move) {
    reset();
    return {std::nullopt, true};
  }
  if (!recovering) standing_since_ = -1.0, recovering_until_ = stamp + cfg.drive_time;
  return {move, false};
}

}  // namespace agv
