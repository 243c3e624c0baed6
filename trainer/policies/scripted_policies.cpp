#include "policies/scripted_policies.hpp"

#include <cmath>
#include <limits>

#include "agv/kinematics.hpp"

namespace agv::policies {
namespace {

class StraightPolicy : public Policy {
 public:
  explicit StraightPolicy(double speed) : speed_(speed) {}
  std::string name() const override { return "straight"; }
  Command act(const PolicyInput&) override { return {0.0, speed_, -1}; }

 private:
  double speed_;
};

class TentacleRulePolicy : public Policy {
 public:
  TentacleRulePolicy(const StateSpec& spec, const TentacleRuleConfig& cfg) : spec_(spec), cfg_(cfg) {}
  std::string name() const override { return "tentacle-rule"; }

  Command act(const PolicyInput& in) override {
    const TentacleFamily& fam = spec_.tentacles;
    const float* free_s = in.s.data() + spec_.free_length_offset();  // normalized by L_D
    const float* free_b = free_s + fam.n;
    const double horizon = spec_.zones.collision.length;
    int best = -1, longest = fam.middle();
    double best_cost = std::numeric_limits<double>::infinity();
    for (int k = 0; k < fam.n; ++k) {
      if (free_s[k] > free_s[longest]) longest = k;
      if (free_s[k] < 1.0f) continue;  // D_s blocked
      const Pose2 end = drive_arc(in.pose, fam.curvature(k), horizon);
      const PathProjection p = in.path.project(end.position());
      const double heading_error = wrap_angle(end.theta - std::atan2(p.tangent.y, p.tangent.x));
      const double cost = std::abs(p.lateral) + cfg_.heading_weight * std::abs(heading_error) +
                          cfg_.clearance_weight * (1.0 - free_b[k]);
      if (cost < best_cost) best_cost = cost, best = k;
    }
    if (best < 0) {
      if (free_s[longest] * horizon < cfg_.stop_below) return {0.0, 0.0, longest};
      best = longest;
    }
    return {fam.curvature(best), cfg_.speed, best};
  }

 private:
  StateSpec spec_;
  TentacleRuleConfig cfg_;
};

}  // namespace

std::unique_ptr<Policy> make_straight_policy(double speed) { return std::make_unique<StraightPolicy>(speed); }

std::unique_ptr<Policy> make_tentacle_rule_policy(const StateSpec& spec, const TentacleRuleConfig& cfg) {
  return std::make_unique<TentacleRulePolicy>(spec, cfg);
}

}  // namespace agv::policies
