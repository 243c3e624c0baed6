#include "agv/back_up.hpp"

#include <algorithm>
#include <cmath>

#include "agv/geometry.hpp"

namespace agv {
namespace {

constexpr double kAtRest = 0.01;  // [m]: a standing AGV that has moved farther still rolls

}  // namespace

BackUp::BackUp(const BackUpConfig& cfg, const StateSpec& spec, double body_front)
    : memory_(cfg.memory, spec.laser.beams),
      body_{-cfg.body_rear, body_front, -0.5 * spec.zones.collision.width, 0.5 * spec.zones.collision.width},
      range_at_stop_(static_cast<std::size_t>(spec.sectors)) {}

std::optional<double> BackUp::step(const BackUpConfig& cfg, const Pose2& pose, double stamp, bool standing, bool shut,
                                   const StateBuilder& builder) {
  if (!cfg.enabled) return std::nullopt;  // nor is the memory kept: switched on later, it backs up once it has a trail
  memory_.record(pose, builder.points_x(), builder.points_y(), stamp);
  if (backing_) {
    const double left = distance_ - norm(pose.position() - from_);
    if (left > 0.0 && rear_clear(cfg, pose, stamp, left, builder)) return cfg.speed;
    backing_ = have_stop_ranges_ = false;  // done: the planner's turn, a new stop starts afresh
    return std::nullopt;
  }
  if (!standing) {
    have_stop_ranges_ = false;
    return std::nullopt;
  }
  // The ranges to compare with are taken where the AGV came to rest: while
  // it still rolls, its own motion brings things nearer.
  if (!have_stop_ranges_ || norm(pose.position() - stop_position_) > kAtRest) {
    const auto r = builder.sector_range();
    std::copy(r.begin(), r.end(), range_at_stop_.begin());
    have_stop_ranges_ = true;
    stop_position_ = pose.position();
  }
  if (!((shut && cfg.when_shut) || something_approaches(cfg, builder))) return std::nullopt;
  distance_ = clear_distance(cfg, pose, stamp, builder);
  if (distance_ <= 0.0) return std::nullopt;
  backing_ = true;
  from_ = pose.position();
  return cfg.speed;
}

double BackUp::clear_distance(const BackUpConfig& cfg, const Pose2& pose, double stamp, const StateBuilder& builder) const {
  const double step = std::max(cfg.distance_step, 0.01);  // a step of 0 would never end
  for (double d = cfg.distance; d >= cfg.min_distance - 1e-9; d -= step)
    if (rear_clear(cfg, pose, stamp, d, builder)) return d;
  return 0.0;
}

bool BackUp::something_approaches(const BackUpConfig& cfg, const StateBuilder& builder) const {
  const auto r = builder.sector_range();
  for (std::size_t k = 0; k < r.size(); ++k)
    if (std::abs(builder.sector_angle(static_cast<int>(k))) <= 0.5 * M_PI && r[k] <= cfg.approach_within &&
        range_at_stop_[k] - r[k] >= cfg.approach)
      return true;
  return false;
}

bool BackUp::rear_clear(const BackUpConfig& cfg, const Pose2& pose, double stamp, double length, const StateBuilder& builder) const {
  const Box swept{-cfg.body_rear - length - cfg.margin, -cfg.body_rear, body_.y_min, body_.y_max};
  const auto xs = builder.points_x(), ys = builder.points_y();
  for (std::size_t i = 0; i < xs.size(); ++i)
    if (contains(swept, {xs[i], ys[i]})) return false;
  if (memory_.return_in(pose, swept, stamp)) return false;
  // The centre line of the body's rear face, back to the swept box's end.
  return memory_.came_along(pose, {-cfg.body_rear, 0.0}, {swept.x_min, 0.0}, body_, stamp);
}

}  // namespace agv
