#pragma once
// The reward of the paper's eq. (3): R = r^q + r^n + r^c + r^D.
//   r^q  progress along the path tangent, w_tangent * delta_s / (v dt):
//        +w_tangent for a full step forward, negative when backing away
//   r^n  -w_normal * delta|d_n| / (v dt): negative when the normal distance to
//        the path grows, positive when the AGV returns to it
//   r^c  collision penalty (-100) on contact with an obstacle, an AGV or an edge
//   r^D  eq. (4) for the chosen tentacle (zone_class.hpp), times w_zone; 0 while
//        stopped (no tentacle is followed, so standing still earns nothing)
//   r^w  not in the paper: -stop_cost for each step stopped. With eq. (3) alone
//        a stop scores 0 while a step on a tentacle whose D_s touches something
//        scores about -0.5, so a policy learns to stand in front of an obstacle
//        for ever (every failure of the first shipped model was such a
//        timeout). A wait now costs as much as an uncomfortable step, so it
//        pays only while it avoids a collision.
//   r^s  not in the paper: -shield_cost for each step the vehicle's safety
//        shield changed the action, in training through the shield
//        (env.shield, learn/collector.hpp): the policy learns to choose what
//        the shield lets through instead of leaving safety to it.
//   r^l  not in the paper: -lateral_cost * min(1, |d_n| / (W/2)) per step, the
//        distance from the path as a share of the half aisle: r^n only prices
//        moving away from the path, so a policy that stays off it after an
//        obstacle pays nothing (the paper claims less deviation than a rule).
// The scaling by v dt keeps r^q and r^n comparable to r^D whatever the speed.
namespace agv::sim {

struct RewardConfig {
  double w_tangent = 1.0;
  double w_normal = 1.0;
  double collision = -100.0;
  double w_zone = 1.0;
  double stop_cost = 0.5;  // r^w per stopped step (0 = the paper's eq. (3) as printed)
  double shield_cost = 0.0;  // r^s per step the shield intervened (with env.shield)
  double lateral_cost = 0.0;  // r^l per step at the aisle's edge (0 on the path, linear in between)
};

struct RewardTerms {
  double tangent = 0.0;    // r^q
  double normal = 0.0;     // r^n
  double collision = 0.0;  // r^c
  double zone = 0.0;       // r^D
  double wait = 0.0;       // r^w
  double shield = 0.0;     // r^s: set by the collector, which drives through the shield (the simulator has none)
  double lateral = 0.0;    // r^l
  double total() const { return tangent + normal + collision + zone + wait + shield + lateral; }
  RewardTerms& operator+=(const RewardTerms& o) {
    tangent += o.tangent, normal += o.normal, collision += o.collision, zone += o.zone, wait += o.wait, shield += o.shield,
        lateral += o.lateral;
    return *this;
  }
};

// The range one step's reward can take: what a remote worker's transitions
// are checked against. |r^q| and |r^n| are at most w per full step (a step
// moves at most v dt; 1.5 leaves room for a steering step's geometry).
struct RewardBounds {
  double min = 0.0, max = 0.0;
};
inline RewardBounds reward_bounds(const RewardConfig& w) {
  const double motion = 1.5 * (w.w_tangent + w.w_normal);
  return {w.collision - motion - 1.5 * w.w_zone - w.stop_cost - w.shield_cost - w.lateral_cost, motion + w.w_zone};
}

}  // namespace agv::sim
