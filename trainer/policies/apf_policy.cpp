#include "policies/apf_policy.hpp"

#include <algorithm>
#include <cmath>

namespace agv::policies {
namespace {

class ApfPolicy : public Policy {
 public:
  ApfPolicy(const StateSpec& spec, const ApfConfig& cfg) : spec_(spec), cfg_(cfg) {}
  std::string name() const override { return "apf"; }

  Command act(const PolicyInput& in) override {
    // Everything in the body frame: x forward, y left.
    const PathProjection& proj = in.state.projection();
    const double s_target = std::min(proj.s + spec_.lookahead, in.goal_s);
    const Vec2 target = to_body(in.pose, in.path.point_at(s_target));
    Vec2 force = (cfg_.attraction / std::max(1e-6, norm(target))) * target;
    const auto xs = in.state.points_x(), ys = in.state.points_y();
    double nearest_ahead = 1e9;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const Vec2 p{xs[i], ys[i]};
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      const double d = norm(p);
      if (p.x > 0 && std::abs(p.y) < 0.25) nearest_ahead = std::min(nearest_ahead, p.x - 0.3);
      if (d < 1e-6 || d > cfg_.influence) continue;
      // Khatib: magnitude k (1/d - 1/d0) / d^2, away from the point.
      const double mag = cfg_.repulsion * (1.0 / d - 1.0 / cfg_.influence) / (d * d);
      force = force - (mag / d) * p;
    }
    // The aisle edges push along the path normal.
    const double half = 0.5 * in.path.aisle_width();
    const Vec2 n_world = left_normal(proj.tangent);
    const Vec2 n{dot(n_world, in.pose.heading()), cross(in.pose.heading(), n_world)};  // body-frame left normal
    for (const double side : {+1.0, -1.0}) {
      const double d = std::max(0.05, half - side * proj.lateral);  // to the left (+) / right (-) edge
      if (d < cfg_.influence) force = force - (side * cfg_.edge_repulsion * (1.0 / d - 1.0 / cfg_.influence) / (d * d)) * n;
    }
    if (nearest_ahead < cfg_.stop_below) return {0.0, 0.0, -1};
    const double heading_error = std::atan2(force.y, force.x);
    const double curvature = std::clamp(cfg_.heading_gain * heading_error, -cfg_.max_curvature, cfg_.max_curvature);
    return {curvature, cfg_.speed, -1};
  }

 private:
  StateSpec spec_;
  ApfConfig cfg_;
};

}  // namespace

std::unique_ptr<Policy> make_apf_policy(const StateSpec& spec, const ApfConfig& cfg) {
  return std::make_unique<ApfPolicy>(spec, cfg);
}

}  // namespace agv::policies
