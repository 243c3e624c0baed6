#include "agv/safety_shield.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "agv/config_check.hpp"

namespace agv {

Status ShieldConfig::validate() const {
  return check_in_range({{"shield.max_deceleration", max_deceleration, 0.01, 20.0},
                         {"shield.latency", latency, 0.0, 2.0},
                         {"shield.body_front", body_front, 0.01, 10.0},
                         {"shield.body_width", body_width, 0.01, 10.0},
                         {"shield.sweep_margin", sweep_margin, 0.0, 1.0},
                         {"shield.margin", margin, 0.0, 2.0},
                         {"shield.time_to_contact", time_to_contact, 0.0, 30.0},
                         {"shield.min_closing_speed", min_closing_speed, 0.0, 10.0},
                         {"shield.ttc_half_angle", ttc_half_angle, 0.0, M_PI},
                         {"shield.side_half_angle", side_half_angle, ttc_half_angle, M_PI},
                         {"shield.side_min_closing", side_min_closing, 0.0, 10.0},
                         {"shield.closing_hold", closing_hold, 0.0, 30.0},
                         {"shield.hold_min_closing", hold_min_closing, 0.0, 10.0},
                         {"shield.slow_min_speed", slow_min_speed, 0.01, 10.0},
                         {"shield.creep_speed", creep_speed, 0.01, 1.0},
                         {"shield.creep_margin", creep_margin, 0.0, 0.5}});
}

Closing closing_in(const ShieldConfig& cfg, const StateBuilder& builder, double speed) {
  const auto closing = builder.sector_closing();
  const auto range = builder.sector_range();
  Closing fastest;
  for (std::size_t k = 0; k < closing.size(); ++k) {
    const double a = builder.sector_angle(static_cast<int>(k));
    const bool ahead = std::abs(a) <= cfg.ttc_half_angle, beside = !ahead && std::abs(a) <= cfg.side_half_angle;
    if (!(ahead && closing[k] >= cfg.min_closing_speed) && !(beside && closing[k] >= cfg.side_min_closing)) continue;
    // Beside, what comes at the AGV itself, not what passes it (StateBuilder::sector_approach, at most closing[k]).
    const double v = ahead ? closing[k] : builder.sector_approach(static_cast<int>(k));
    if (beside && v < cfg.side_min_closing) continue;
    const double gap = range[k] - cfg.body_front;
    if (gap / (v + std::max(0.0, speed * std::cos(a))) < cfg.time_to_contact && v > fastest.speed) fastest = {v, static_cast<int>(k)};
  }
  return fastest;
}

namespace {

// How far the body reaches from the arc of `curvature` as it drives along
// it: the front's outer corner on an arc, the half width when straight.
double sweep_half_width(const ShieldConfig& cfg, double curvature) {
  const double r = 1.0 / std::abs(curvature);  // +inf when straight: the sweep is the body's half width
  return std::isfinite(r) ? std::hypot(r + 0.5 * cfg.body_width, cfg.body_front) - r : 0.5 * cfg.body_width;
}

}  // namespace

double creep_free_length(const ShieldConfig& cfg, const StateBuilder& builder, double curvature) {
  const double half = sweep_half_width(cfg, curvature) + cfg.creep_margin;
  return builder.free_length_for(curvature, Band{2.0 * half, builder.spec().zones.collision.length});
}

double swept_free_length(const ShieldConfig& cfg, const StateBuilder& builder, double curvature) {
  const double free = builder.free_lengths_for(curvature).collision;
  const Band& ds = builder.spec().zones.collision;
  const double half = sweep_half_width(cfg, curvature) + cfg.sweep_margin;
  if (half <= 0.5 * ds.width || !(free > 0.0)) return free;
  return std::min(free, builder.free_length_for(curvature, Band{2.0 * half, ds.length}));
}

ShieldResult apply_shield(const ShieldConfig& cfg, const StateBuilder& builder, const Action& action) {
  ShieldResult r{false, false, action.k, action.curvature, action.speed, {}};
  if (!cfg.enabled || action.stop) return r;
  if (cfg.motion_aware) {
    if (const Closing c = closing_in(cfg, builder, action.speed); c.sector >= 0) {
      r.intervened = r.closing = true;
      r.closing_return = c;
      r.speed = 0.0;
      return r;
    }
  }
  const Band& ds = builder.spec().zones.collision;
  const double needed = std::min(cfg.braking_distance(action.speed), ds.length);
  const double chosen_free = swept_free_length(cfg, builder, action.curvature);
  if (chosen_free >= needed) return r;

  r.intervened = true;
  // The family by nearness in curvature to the chosen tentacle (ties: the
  // lower k), searched outwards: the first whose D_s is clear along its whole
  // length is the one to take, so most interventions look at a few tentacles,
  // not all; the first clear for the braking distance is kept in case none is.
  const TentacleFamily& fam = action.family;
  std::array<double, 256> gap{};  // n <= 255 (TentacleFamily::validate)
  std::array<int, 256> order{};
  for (int k = 0; k < fam.n; ++k) gap[k] = std::abs(fam.curvature(k) - action.curvature), order[k] = k;
  std::sort(order.begin(), order.begin() + fam.n, [&](int a, int b) { return gap[a] < gap[b] || (gap[a] == gap[b] && a < b); });
  int take = -1, slow = -1;
  double slow_speed = 0.0;
  for (int i = 0; i < fam.n; ++i) {
    const int k = order[i];
    const double free = k == action.k ? chosen_free : swept_free_length(cfg, builder, fam.curvature(k));
    if (slow < 0 && cfg.slow_down) {
      const double v = std::min(action.speed, cfg.speed_for(free));
      if (v >= cfg.slow_min_speed) slow = k, slow_speed = v;
    }
    if (k == action.k) continue;  // blocked at its speed: the reason the shield is here
    if (free >= ds.length) {
      take = k;
      break;
    }
    if (take < 0 && free >= needed) take = k;
  }
  if (take < 0 && slow >= 0) take = slow, r.speed = slow_speed;
  if (take < 0 && cfg.creep) {  // the body's own room, a few cm to spare, at a crawl
    const double needed_creeping = cfg.braking_distance(cfg.creep_speed);
    for (int i = 0; i < fam.n && take < 0; ++i)
      if (creep_free_length(cfg, builder, fam.curvature(order[i])) >= needed_creeping)
        take = order[i], r.speed = std::min(action.speed, cfg.creep_speed);
  }
  if (take >= 0) {
    r.k = take;
    r.curvature = fam.curvature(take);
    return r;
  }
  r.speed = 0.0;  // nothing is safe: stop on the chosen tentacle
  return r;
}

}  // namespace agv
