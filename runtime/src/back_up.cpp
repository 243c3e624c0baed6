#include "agv/back_up.hpp"

#include <algorithm>
#include <cmath>

#include "agv/config_check.hpp"
#include "agv/geometry.hpp"
#include "agv/kinematics.hpp"

namespace agv {
namespace {

constexpr double kAtRest = 0.01;  // [m]: a standing AGV that has moved farther still rolls
constexpr double kStrip = 0.05;   // [m] of the rear face's sweep tested at a time

// How deep p lies in the box: its distance to the nearest face, < 0 outside.
double depth_in(const Box& b, Vec2 p) { return std::min({p.x - b.x_min, b.x_max - p.x, p.y - b.y_min, b.y_max - p.y}); }

}  // namespace

Status BackUpConfig::validate() const {
  AGV_RETURN_IF_ERROR(check_in_range({{"back_up.distance", distance, 0.01, 5.0},
                                      {"back_up.min_distance", min_distance, 0.01, distance},
                                      {"back_up.distance_step", distance_step, 0.01, 5.0},
                                      {"back_up.speed", speed, 0.01, 2.0},
                                      {"back_up.escape_speed", escape_speed, 0.01, 2.0},
                                      {"back_up.escape_bearing", escape_bearing, 0.0, M_PI},
                                      {"back_up.escape_min_approach", escape_min_approach, 0.0, 10.0},
                                      {"back_up.body_rear", body_rear, 0.01, 10.0},
                                      {"back_up.margin", margin, 0.0, 2.0},
                                      {"back_up.approach", approach, 0.001, 5.0},
                                      {"back_up.approach_within", approach_within, 0.0, 20.0},
                                      {"back_up.max_curvature", max_curvature, 0.0, 100.0}}));
  return memory.validate();
}

BackUp::BackUp(const BackUpConfig& cfg, const StateSpec& spec, double body_front)
    : memory_(cfg.memory, spec.laser.beams),
      body_{-cfg.body_rear, body_front, -0.5 * spec.zones.collision.width, 0.5 * spec.zones.collision.width},
      near_(static_cast<std::size_t>(spec.laser.beams) + memory_.capacity()),
      range_at_stop_(static_cast<std::size_t>(spec.sectors)) {}

std::optional<BackUpMove> BackUp::step(const BackUpConfig& cfg, const Pose2& pose, double stamp, bool standing, bool shut,
                                       const StateBuilder& builder) {
  if (!cfg.enabled) return std::nullopt;  // nor is the memory kept: switched on later, it backs up once it has a trail
  memory_.record(pose, builder.points_x(), builder.points_y(), stamp);
  if (backing_) {
    // Done after its distance, or after twice the time that takes: a pose
    // that does not follow (the vehicle's rear field holds it, or the
    // localisation froze) must not keep it reversing.
    const double left = distance_ - norm(pose.position() - from_);
    const bool in_time = stamp >= since_ && stamp - since_ <= 2.0 * distance_ / move_.speed;
    if (left > 0.0 && in_time && free_behind(cfg, pose, stamp, move_.curvature, left + cfg.margin, builder) >= left + cfg.margin - 1e-9)
      return move_;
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
  const bool out_of_dead_end = shut && cfg.when_shut;
  const int approaching = approaching_sector(cfg, builder);
  if (!(out_of_dead_end || approaching >= 0)) return std::nullopt;
  // No trail at all (not even ahead, as after a turn on the spot): out of a
  // dead end it backs straight over ground it never saw, under the vehicle's
  // rear field (cold_start).
  cold_ = out_of_dead_end && cfg.cold_start && !memory_.has_trail(pose, cfg.min_distance, stamp);
  move_ = {cfg.speed, 0.0};
  if (approaching >= 0 && std::abs(builder.sector_angle(approaching)) >= cfg.escape_bearing &&
      builder.sector_approach(approaching) >= cfg.escape_min_approach)
    move_.speed = cfg.escape_speed;
  distance_ = clear_distance(cfg, pose, stamp, 0.0, builder);
  // Out of a dead end the way it came, where that is clear at least as far
  // as straight back. Away from something coming at it, straight: an arc
  // swings the rear sideways, across the way of a mover beside it.
  if (const auto k = out_of_dead_end && cfg.along_trail ? trail_curvature(cfg, pose, stamp) : std::nullopt; k && *k != 0.0)
    if (const double d = clear_distance(cfg, pose, stamp, *k, builder); d > 0.0 && d >= distance_) move_.curvature = *k, distance_ = d;
  if (distance_ <= 0.0) return std::nullopt;
  backing_ = true;
  from_ = pose.position();
  since_ = stamp;
  return move_;
}

std::optional<double> BackUp::trail_curvature(const BackUpConfig& cfg, const Pose2& pose, double stamp) const {
  const std::optional<Vec2> p = memory_.trail_behind(pose, cfg.distance, stamp);
  if (!p) return std::nullopt;
  // The circle through o, tangent to the heading there, through p (as pure
  // pursuit's): x^2 + (y - 1/k)^2 = 1/k^2 gives k = 2 y / |p|^2.
  return std::clamp(2.0 * p->y / norm2(*p), -cfg.max_curvature, cfg.max_curvature);
}

double BackUp::clear_distance(const BackUpConfig& cfg, const Pose2& pose, double stamp, double curvature, const StateBuilder& builder) {
  const double free = free_behind(cfg, pose, stamp, curvature, cfg.distance + cfg.margin, builder);
  const double step = std::max(cfg.distance_step, 0.01);  // a step of 0 would never end
  for (double d = cfg.distance; d >= cfg.min_distance - 1e-9; d -= step)
    if (d + cfg.margin <= free + 1e-9) return d;
  return 0.0;
}

int BackUp::approaching_sector(const BackUpConfig& cfg, const StateBuilder& builder) const {
  const auto r = builder.sector_range();
  const auto closing = builder.sector_closing();
  int fastest = -1;
  for (std::size_t k = 0; k < r.size(); ++k)
    if (std::abs(builder.sector_angle(static_cast<int>(k))) <= 0.5 * M_PI && r[k] <= cfg.approach_within &&
        range_at_stop_[k] - r[k] >= cfg.approach && (fastest < 0 || closing[k] > closing[static_cast<std::size_t>(fastest)]))
      fastest = static_cast<int>(k);
  return fastest;
}

Box BackUp::sweep_bounds(double curvature, double limit) const {
  Box b = body_;
  const int strips = static_cast<int>(std::ceil(limit / kStrip - 1e-9));
  for (int j = 1; j <= strips; ++j) b = merge(b, outer_bounds(BodyFrame(drive_arc(Pose2{}, curvature, -std::min(limit, j * kStrip))), body_));
  // Between two strips' poses a corner moves less than a strip (plus the turn's share).
  return {b.x_min - kStrip, b.x_max + kStrip, b.y_min - kStrip, b.y_max + kStrip};
}

double BackUp::free_behind(const BackUpConfig& cfg, const Pose2& pose, double stamp, double curvature, double limit,
                           const StateBuilder& builder) {
  // A return the footprint takes in once o has backed a strip ends the
  // back-up there: one the rear face sweeps over or, on an arc, one beside
  // the body as it turns. A return already inside the footprint where the
  // AGV stands (at the front face, a flank, or one seen inside the body) is
  // no reason to stay when backing straight, which takes the footprint away
  // from it or past it; on an arc it ends the back-up once it lies deeper
  // in, as the body turns into it. Only returns in the box that holds the
  // whole sweep are looked at (a few, of the thousands remembered).
  const bool straight = curvature == 0.0;
  const int strips = static_cast<int>(std::ceil(limit / kStrip - 1e-9));
  const Box bounds = sweep_bounds(curvature, limit);
  std::size_t n = 0;
  const auto keep = [&](Vec2 p) { return contains(bounds, p) && !(straight && depth_in(body_, p) > 0.0); };
  const auto xs = builder.points_x(), ys = builder.points_y();
  for (std::size_t i = 0; i < xs.size() && n < near_.size(); ++i)
    if (const Vec2 p{xs[i], ys[i]}; keep(p)) near_[n++] = p;  // (NaN: not a return, fails)
  const std::size_t end = n + memory_.returns_in(pose, bounds, stamp, std::span(near_).subspan(n));
  for (std::size_t i = n; i < end; ++i)
    if (keep(near_[i])) near_[n++] = near_[i];
  double free = limit;
  if (straight) {
    // The strip in which the rear face reaches the nearest return behind it.
    for (std::size_t i = 0; i < n; ++i)
      if (const Vec2 p = near_[i]; p.y > body_.y_min && p.y < body_.y_max && p.x < body_.x_min && body_.x_min - p.x < limit)
        free = std::min(free, kStrip * std::floor((body_.x_min - p.x) / kStrip));
  } else {
    for (int j = 0; j < strips && free == limit; ++j) {
      const double back = j * kStrip;
      const BodyFrame after(drive_arc(Pose2{}, curvature, -std::min(limit, back + kStrip)));  // in the body frame of `pose`
      for (std::size_t i = 0; i < n; ++i) {
        const double now = depth_in(body_, near_[i]), then = depth_in(body_, after.of(near_[i]));
        if (then > 0.0 && then > now + 1e-9) free = back;
      }
    }
  }
  // Up to there, strip by strip, over the trail (a cold start has none).
  if (cold_) return free;
  for (int j = 0; j * kStrip < free; ++j) {
    const double back = j * kStrip, length = std::min(kStrip, free - back);
    if (!memory_.came_along(drive_arc(pose, curvature, -back), {-cfg.body_rear, 0.0}, {-cfg.body_rear - length, 0.0}, body_, stamp))
      return back;
  }
  return free;
}

}  // namespace agv
