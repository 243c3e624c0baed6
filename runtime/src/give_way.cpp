#include "agv/give_way.hpp"

#include "agv/config_check.hpp"
#include "agv/kinematics.hpp"

namespace agv {

Status GiveWayConfig::validate() const {
  AGV_RETURN_IF_ERROR(check_in_range({{"give_way.own_half", own_half, 0.0, 10.0},
                                      {"give_way.ahead", ahead, 0.01, 10.0},
                                      {"give_way.range", range, 0.1, 100.0},
                                      {"give_way.min_speed", min_speed, 0.0, 10.0},
                                      {"give_way.min_matched", static_cast<double>(min_matched), 1.0, 100.0}}));
  return movers.validate();
}

void GiveWay::observe(const GiveWayConfig& cfg, const StateBuilder& builder) {
  if (cfg.enabled) tracker_.update(cfg.movers, builder.points_x(), builder.points_y(), builder.frame_change());
}

bool GiveWay::oncoming_mover(const GiveWayConfig& cfg, const BodyFrame& frame, const PathProjection& projection) const {
  const double side = cfg.keep_left ? -1.0 : 1.0;  // the oncoming half's side of the path
  const Vec2 along = projection.tangent, across = side * left_normal(projection.tangent);
  for (const Mover& m : tracker_.movers()) {
    if (m.matched < cfg.min_matched || m.centroid.x <= 0.0 || norm(m.centroid) > cfg.range) continue;
    const Vec2 v = frame.world(m.velocity) - frame.origin;  // world directions
    const Vec2 at = frame.world(m.centroid) - frame.origin;
    if (dot(v, along) <= -cfg.min_speed && side * projection.lateral + dot(at, across) > 0.0) return true;
  }
  return false;
}

bool GiveWay::waits(const GiveWayConfig& cfg, const Pose2& pose, const PathProjection& projection, double curvature) const {
  if (!cfg.enabled) return false;
  const double side = cfg.keep_left ? -1.0 : 1.0;
  if (side * projection.lateral > cfg.own_half) return false;  // already in the oncoming half: passing
  const BodyFrame frame(pose);
  const Vec2 then = frame.world(drive_arc(Pose2{}, curvature, cfg.ahead).position()) - frame.origin;
  if (side * projection.lateral + side * dot(then, left_normal(projection.tangent)) <= cfg.own_half) return false;
  return oncoming_mover(cfg, frame, projection);
}

}  // namespace agv
