#include "agv/state_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace agv {
namespace {

constexpr int kApproachWindow = 12;      // beams either side searched for a return's previous place
constexpr float kApproachMatch = 0.15f;  // [m]: 1.5 m/s for a scan; farther, it is another surface

constexpr double kPoseSpeedTolerance = 0.2;  // [m/s] between the pose's change and the measured speed

float clampf(double v, double lo, double hi) { return static_cast<float>(std::clamp(v, lo, hi)); }

std::vector<double> reference_curvatures(const TentacleFamily& family) {
  std::vector<double> c;
  for (int k = 0; k < family.n; ++k) c.push_back(family.curvature(k));
  return c;
}

}  // namespace

StateBuilder::StateBuilder(const StateSpec& spec)
    : spec_(spec), reference_zones_(reference_curvatures(spec.tentacles), spec.zones) {
  // Room for the edges near the AGV on any ordinary path, so that a planner
  // built off the control thread (a hot-swapped model) never allocates there.
  near_edges_.reserve(512);
  lane_edges_.reserve(512);
  edge_ids_.reserve(512);
  const int n = spec_.laser.beams;
  wedges_ = sector_wedges(spec_.laser, spec_.sectors);
  beam_cos_.resize(n);
  beam_sin_.resize(n);
  const std::size_t padded = (static_cast<std::size_t>(n) + 7) / 8 * 8;
  xs_.assign(padded, std::numeric_limits<float>::quiet_NaN());
  ys_.assign(padded, std::numeric_limits<float>::quiet_NaN());
  previous_.assign(static_cast<std::size_t>(spec_.sectors), 0.0f);
  range_.assign(static_cast<std::size_t>(spec_.sectors), 0.0f);
  closing_.assign(static_cast<std::size_t>(spec_.sectors), 0.0f);
  laser_min_.assign(static_cast<std::size_t>(spec_.sectors), 0.0f);
  predicted_.assign(static_cast<std::size_t>(spec_.sectors), 0.0f);
  previous_xs_.assign(static_cast<std::size_t>(n), std::numeric_limits<float>::quiet_NaN());
  previous_ys_.assign(static_cast<std::size_t>(n), std::numeric_limits<float>::quiet_NaN());
  compared_xs_ = previous_xs_;
  compared_ys_ = previous_ys_;
  moved_beam_.resize(n);
  moved_dist2_.resize(n);
  sector_of_beam_.resize(n);
  const int sectors = spec_.sectors;
  sector_beams_.assign(static_cast<std::size_t>(sectors), 0);
  for (int i = 0; i < n; ++i) {
    const double a = spec_.laser.mount_yaw + spec_.laser.angle(i);
    beam_cos_[i] = static_cast<float>(std::cos(a));
    beam_sin_[i] = static_cast<float>(std::sin(a));
    sector_of_beam_[i] = spec_.sector_of(i);
    ++sector_beams_[sector_of_beam_[i]];
  }
  sector_first_.assign(static_cast<std::size_t>(sectors) + 1, 0);
  for (int k = 0; k < sectors; ++k) sector_first_[k + 1] = sector_first_[k] + sector_beams_[k];
  reference_reach_ = reference_reach();
  runs_per_tentacle_ = (spec_.sectors + 1) / 2;
  point_runs_.resize(reference_zones_.size() * runs_per_tentacle_);
  point_run_count_.assign(reference_zones_.size(), 0);
  contact_keys_.resize(reference_zones_.size());
  reference_lengths_.assign(reference_zones_.size(), ZoneFreeLengths{spec_.zones.collision.length, spec_.zones.warning.length});
  // Each sector's centre beam: the middle of the beams i with i * sectors / beams == k.
  sector_angle_.resize(static_cast<std::size_t>(sectors));
  for (int k = 0, first = 0; k < sectors; first += sector_beams_[k], ++k) {
    const int last = first + sector_beams_[k] - 1;
    sector_angle_[k] = spec_.laser.mount_yaw + spec_.laser.angle((first + std::max(first, last)) / 2);
  }
}

std::vector<float> StateBuilder::reference_reach() const {
  const LaserConfig& laser = spec_.laser;
  const int sectors = spec_.sectors;
  std::vector<float> reach(reference_zones_.size() * static_cast<std::size_t>(sectors), -std::numeric_limits<float>::infinity());
  // The returns are worked out in float, each within a micrometre or so of its
  // beam's exact ray: the band grown by a millimetre on each side holds every
  // return the pass could count, and a millimetre more along the ray covers
  // the nearest return's own rounding.
  const Band grown{spec_.zones.warning.width + 2e-3, spec_.zones.warning.length + 2e-3};
  for (std::size_t t = 0; t < reference_zones_.size(); ++t) {
    for (int i = 0; i < laser.beams; ++i) {
      const double d = farthest_along_ray(reference_zones_.curvatures()[t], grown, laser.mount, direction(laser.mount_yaw + laser.angle(i)));
      float& r = reach[t * sectors + sector_of_beam_[i]];
      r = std::max(r, static_cast<float>(d + 1e-3));
    }
  }
  return reach;
}

void StateBuilder::prepare(const GlobalPath& path) {
  if (near_edges_.capacity() < path.edges().size()) near_edges_.reserve(path.edges().size());
  if (lane_edges_.capacity() < path.edges().size()) lane_edges_.reserve(path.edges().size());
  if (edge_ids_.capacity() < path.edges().size()) edge_ids_.reserve(path.edges().size());
}

void StateBuilder::scan_to_points(std::span<const float> ranges, std::span<float> sector_min) {
  // Readings as laser_scan.hpp reads them, in branch-free loops the compiler
  // vectorizes (through plain pointers: stores through a vector's operator[]
  // could alias its own members, which keeps the loops scalar). First every
  // beam to a point, an invalid or no-return reading to a NaN one; then each
  // sector's minimum and invalid count (its beams are consecutive).
  const LaserConfig& laser = spec_.laser;
  const float* r = ranges.data();
  const float* bc = beam_cos_.data();
  const float* bs = beam_sin_.data();
  float* xs = xs_.data();
  float* ys = ys_.data();
  const RangeLimits limits(laser);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inv_max = static_cast<float>(1.0 / laser.range_max);
  const float mx = static_cast<float>(laser.mount.x), my = static_cast<float>(laser.mount.y);
  const int n = laser.beams;
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    const float range = (limits.unknown(r[i]) | limits.no_return(r[i])) ? nan : r[i];
    xs[i] = mx + range * bc[i];
    ys[i] = my + range * bs[i];
  }
  blind_sectors_ = 0;
  const float range_min = static_cast<float>(laser.range_min);
  for (int k = 0, first = 0; k < spec_.sectors; first += sector_beams_[k], ++k) {
    const int end = first + sector_beams_[k];
    int unknown = 0;
    float m = 1.0f;  // no return: the sector's far end
#pragma omp simd reduction(+ : unknown) reduction(min : m)
    for (int i = first; i < end; ++i) {
      const bool invalid = limits.unknown(r[i]);
      unknown += invalid;
      const float normalized = (invalid | limits.no_return(r[i])) ? 1.0f : r[i] * inv_max;
      m = m < normalized ? m : normalized;
    }
    // An isolated invalid beam is dropped; a blind sector's are obstacles at range_min.
    if (unknown > laser.blind_share * sector_beams_[k]) {
      ++blind_sectors_;
      m = std::min(m, range_min * inv_max);
      for (int i = first; i < end; ++i) {
        if (!limits.unknown(r[i])) continue;
        xs[i] = mx + range_min * bc[i];
        ys[i] = my + range_min * bs[i];
      }
    }
    sector_min[k] = m;
    laser_min_[k] = m * static_cast<float>(laser.range_max);  // before the lane edges join in: closing speeds are the laser's
  }
}

// S_motion (v2) and the closing speeds, from this scan's sector minima and
// the previous scan's: a rate is only taken between two scans with known
// stamps at most max_gap apart, and only where both saw a return.
void StateBuilder::update_motion(const Observation& obs, const BodyFrame& frame, std::span<const float> sector_min, std::span<float> state) {
  const double range_max = spec_.laser.range_max, dt = obs.stamp - previous_stamp_;
  const bool usable = have_previous_ && obs.stamp >= 0.0 && dt > 1e-3 && dt <= spec_.max_gap;
  for (int k = 0; k < spec_.sectors; ++k) {
    range_[k] = static_cast<float>(sector_min[k] * range_max);
    const bool seen = sector_min[k] < 0.999f && previous_[k] < 0.999f * range_max;
    const double rate = usable && seen ? (range_[k] - previous_[k]) / dt : 0.0;  // [m/s], < 0: closer
    if (spec_.version >= 2) state[spec_.motion_offset() + k] = clampf(rate / spec_.rate_scale, -2.0, 2.0);
  }
  update_closing(obs, frame, usable ? dt : 0.0);
  std::copy(range_.begin(), range_.end(), previous_.begin());
  // The scan this one was compared with stays for sector_approach; this one is the next's.
  std::swap(compared_xs_, previous_xs_);
  std::swap(compared_ys_, previous_ys_);
  std::copy_n(xs_.begin(), previous_xs_.size(), previous_xs_.begin());
  std::copy_n(ys_.begin(), previous_ys_.size(), previous_ys_.begin());
  previous_pose_ = obs.pose;
  previous_stamp_ = obs.stamp;
  have_previous_ = obs.stamp >= 0.0;
}

// Closing speeds: where the previous scan's returns would lie now had
// nothing moved (each taken through the pose change into this scan's frame
// and binned by its new bearing), the nearest per sector; a sector closes at
// the speed its nearest return is nearer than that. The AGV's own
// translation and turn are taken out exactly, so driving round a bend past a
// wall does not read as something coming at it, and a return that steps out
// from behind another reads as closing in. Laser returns only: the lane's
// virtual walls never move. Where the pose's change disagrees with the
// measured speed by more than kPoseSpeedTolerance (a pose held fixed while
// the path comes in the body frame, a jump of the localisation), the AGV is
// taken to have driven an arc at its speed and measured yaw rate instead
// (straight on when the yaw rate is unknown: the turn is then not taken out).
void StateBuilder::update_closing(const Observation& obs, const BodyFrame& frame, double dt) {
  std::fill(closing_.begin(), closing_.end(), 0.0f);
  own_motion_exact_ = false;
  moved_.dt = 0.0f;
  if (dt <= 0.0) return;
  Vec2 shift = frame.of(previous_pose_.position());
  double turn = wrap_angle(previous_pose_.theta - obs.pose.theta);
  own_motion_exact_ = std::abs(norm(shift) / dt - std::abs(obs.speed)) <= kPoseSpeedTolerance;
  if (!own_motion_exact_) {
    // The arc's end in the previous frame, then the previous origin seen from there.
    const double phi = std::isfinite(obs.yaw_rate) ? obs.yaw_rate * dt : 0.0, along = obs.speed * dt;
    const Vec2 moved = std::abs(phi) < 1e-9 ? Vec2{along, 0.0} : Vec2{along * std::sin(phi) / phi, along * (1.0 - std::cos(phi)) / phi};
    shift = to_body(Pose2{moved.x, moved.y, phi}, {0.0, 0.0});
    turn = -phi;
    own_motion_exact_ = std::isfinite(obs.yaw_rate);
  }
  const LaserConfig& laser = spec_.laser;
  const int n = laser.beams, sectors = spec_.sectors;
  const float c = static_cast<float>(std::cos(turn)), s = static_cast<float>(std::sin(turn));
  const float tx = static_cast<float>(shift.x - laser.mount.x), ty = static_cast<float>(shift.y - laser.mount.y);
  const float per_beam = n > 1 ? static_cast<float>((n - 1) / (laser.angle_max - laser.angle_min)) : 0.0f;  // beams per rad
  // Each previous return seen from the scanner now, in a branch-free pass the
  // compiler vectorizes: its squared distance, and the beam it now lies on as
  // a beam offset from beam i (tan of a small angle: a step moves a return a
  // few beams at most); -1 where it has none (no return, behind, out of view).
  const float* px = previous_xs_.data();
  const float* py = previous_ys_.data();
  int* beam = moved_beam_.data();
  float* dist2 = moved_dist2_.data();
  const float* bc = beam_cos_.data();
  const float* bs = beam_sin_.data();
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    const float ux = tx + c * px[i] - s * py[i], uy = ty + s * px[i] + c * py[i];  // NaN: no return
    const float along = ux * bc[i] + uy * bs[i], across = bc[i] * uy - bs[i] * ux;
    const bool ahead = along > 0.0f;
    // Clamped by value: std::clamp's references made the compiler gather.
    const float raw = across / along * per_beam, limit = static_cast<float>(n);
    const float offset = ahead ? (raw < -limit ? -limit : (raw > limit ? limit : raw)) : 0.0f;
    const int j = i + static_cast<int>(std::round(offset));
    beam[i] = (ahead & (j >= 0) & (j < n)) ? j : -1;
    dist2[i] = ux * ux + uy * uy;
  }
  // The nearest per sector (compared squared: the root is monotone). A step
  // moves a return a few beams at most, so consecutive returns land in one
  // sector for long runs: the run's minimum stays in a register until the
  // sector changes (a minimum stored back to predicted_ every beam made each
  // beam wait for the last one's store).
  std::fill(predicted_.begin(), predicted_.end(), std::numeric_limits<float>::infinity());
  float* predicted = predicted_.data();
  const int* sector_of = sector_of_beam_.data();
  int run_sector = -1;
  float run_min = 0.0f;
  for (int i = 0; i < n; ++i) {
    if (beam[i] < 0) continue;
    const int k = sector_of[beam[i]];
    if (k != run_sector) {
      if (run_sector >= 0) predicted[run_sector] = std::min(predicted[run_sector], run_min);
      run_sector = k, run_min = dist2[i];
    } else {
      run_min = std::min(run_min, dist2[i]);
    }
  }
  if (run_sector >= 0) predicted[run_sector] = std::min(predicted[run_sector], run_min);
  for (float& p : predicted_) p = std::sqrt(p);
  const float far = static_cast<float>(0.999 * laser.range_max), inv_dt = static_cast<float>(1.0 / dt);
  for (int k = 0; k < sectors; ++k)
    if (laser_min_[k] < far && predicted_[k] < far) closing_[k] = std::max(0.0f, (predicted_[k] - laser_min_[k]) * inv_dt);
  moved_ = {c, s, tx, ty, static_cast<float>(dt)};
}

FrameChange StateBuilder::frame_change() const {
  const Vec2 mount = spec_.laser.mount;  // moved_ takes points to the scanner, the frame change to o
  return {moved_.c, moved_.s, {moved_.tx + mount.x, moved_.ty + mount.y}, moved_.dt};
}

// The sector's nearest laser return now, and the previous scan's return
// nearest to it once taken into this frame (within kApproachWindow beams of
// it: a step moves a return a few beams): the same surface a scan ago, had
// it stood. How far the return came towards the scanner along its line of
// sight is its own speed at the AGV. What moves across the line of sight
// (an AGV passing beside, a cart along the wall) comes a few centimetres
// sideways and reads as what it is, not as the sector's closing speed does
// when it steps in front of a farther background. Never more than the
// sector's closing speed: where the nearest return changes surface (a corner
// coming into view) the match can be a point of another one. Where no
// previous return lies within kApproachMatch of it (a part not seen a scan
// ago), its approach is not known yet: 0, and the next scan tells.
float StateBuilder::sector_approach(int k) const {
  if (!(closing_[k] > 0.0f)) return 0.0f;
  const LaserConfig& laser = spec_.laser;
  const std::size_t first = sector_first_[k], end = sector_first_[k + 1];
  std::size_t nearest = end;
  float best = std::numeric_limits<float>::infinity();
  for (std::size_t i = first; i < end; ++i) {
    const float d2 = xs_[i] * xs_[i] + ys_[i] * ys_[i];  // NaN (no return) fails the test
    if (d2 < best) best = d2, nearest = i;
  }
  if (nearest == end) return 0.0f;
  const float px = xs_[nearest] - static_cast<float>(laser.mount.x), py = ys_[nearest] - static_cast<float>(laser.mount.y);
  const int n = laser.beams, b = static_cast<int>(nearest);
  float match = kApproachMatch * kApproachMatch, qx = 0.0f, qy = 0.0f;
  bool found = false;
  for (int i = std::max(0, b - kApproachWindow); i < std::min(n, b + kApproachWindow + 1); ++i) {
    // The previous return as update_closing took it into this frame (NaN: none).
    const float ux = moved_.tx + moved_.c * compared_xs_[i] - moved_.s * compared_ys_[i];
    const float uy = moved_.ty + moved_.s * compared_xs_[i] + moved_.c * compared_ys_[i];
    const float dx = ux - px, dy = uy - py, d2 = dx * dx + dy * dy;
    if (d2 < match) match = d2, qx = ux, qy = uy, found = true;
  }
  if (!found) return 0.0f;
  const float r = std::sqrt(px * px + py * py);
  return std::clamp(((qx - px) * px + (qy - py) * py) / (r * moved_.dt), 0.0f, closing_[k]);
}

void StateBuilder::collect_near_edges(const GlobalPath& path, const BodyFrame& frame) {
  // Only edges the longest zone could reach matter: the zone stays within
  // length + width/2 of o.
  const double reach = spec_.zones.warning.length + 0.5 * spec_.zones.warning.width;
  // And for the lane's returns, what the laser could see.
  const double seen = lane_returns_ ? spec_.laser.range_max + norm(spec_.laser.mount) : 0.0;
  near_edges_.clear();
  lane_edges_.clear();
  edge_ids_.clear();
  path.edges_near(frame.origin, std::max(reach, seen), edge_ids_);
  for (const std::uint32_t i : edge_ids_) {
    const Segment& e = path.edges()[i];
    const double d = distance_to_segment(frame.origin, e);
    if (d > std::max(reach, seen)) continue;
    const Segment body{frame.of(e.a), frame.of(e.b)};
    if (d <= reach) near_edges_.push_back(body);
    if (lane_returns_ && d <= seen) lane_edges_.push_back(body);
  }
}

// Per reference tentacle, the runs of consecutive sectors whose nearest
// return lies within D_b's reach: the other returns lie in neither zone.
// Each run is rounded up to whole vectors of 8 (what it takes in beyond its
// sectors are real returns or the NaN padding: counting them changes
// nothing, and the point pass then has no scalar tail).
void StateBuilder::find_point_runs() {
  const int sectors = spec_.sectors;
  const std::size_t size = xs_.size();
  auto whole_vectors = [size](std::size_t first, std::size_t end) { return std::min(first + (end - first + 7) / 8 * 8, size); };
  for (std::size_t t = 0; t < reference_zones_.size(); ++t) {
    const float* reach = reference_reach_.data() + t * sectors;
    PointRun* runs = point_runs_.data() + t * runs_per_tentacle_;
    int count = 0;
    for (int k = 0; k < sectors; ++k) {
      if (!(laser_min_[k] <= reach[k])) continue;
      const std::size_t first = sector_first_[k], end = sector_first_[k + 1];
      if (count > 0 && runs[count - 1].end >= first) runs[count - 1].end = whole_vectors(runs[count - 1].first, end);
      else runs[count++] = {first, whole_vectors(first, end)};
    }
    point_run_count_[t] = count;
  }
}

void StateBuilder::update_reference_free_lengths() {
  for (std::size_t t = 0; t < reference_zones_.size(); ++t) {
    const std::span<const PointRun> runs(point_runs_.data() + t * runs_per_tentacle_, static_cast<std::size_t>(point_run_count_[t]));
    contact_keys_[t] = reference_zones_.point_keys(t, xs_, ys_, runs);
  }
  reference_zones_.add_edge_contacts(near_edges_, contact_keys_);
  free_lengths_from_keys(reference_zones_.curvatures(), spec_.zones, contact_keys_, reference_lengths_);
}

ZoneFreeLengths StateBuilder::free_lengths_for(double curvature) const {
  const std::span<const double> curvatures = reference_zones_.curvatures();
  for (std::size_t t = 0; t < curvatures.size(); ++t)
    if (curvatures[t] == curvature) return reference_lengths_[t];
  return free_lengths(curvature, spec_.zones, points_x(), points_y(), near_edges_);
}

double StateBuilder::free_length_for(double curvature, const Band& band) const {
  return free_lengths(curvature, ZoneConfig{band, spec_.zones.warning}, points_x(), points_y(), near_edges_).collision;
}

Status StateBuilder::build(const Observation& obs, std::span<float> state) {
  if (state.size() != static_cast<std::size_t>(spec_.size()))
    return {StatusCode::invalid_argument, "state buffer holds " + std::to_string(state.size()) +
                                              " floats, the spec needs " + std::to_string(spec_.size())};
  if (obs.ranges.size() != static_cast<std::size_t>(spec_.laser.beams))
    return {StatusCode::invalid_argument, "scan has " + std::to_string(obs.ranges.size()) +
                                              " ranges, the spec needs " + std::to_string(spec_.laser.beams)};
  if (obs.path == nullptr) return {StatusCode::invalid_argument, "observation has no global path"};
  if (!obs.pose.finite() || !std::isfinite(obs.speed))
    return {StatusCode::invalid_argument, "pose or speed is not finite"};
  const GlobalPath& path = *obs.path;
  prepare(path);

  // S_obs: sector minima (with the lane's edges in view), then the free
  // length of each reference tentacle.
  const BodyFrame frame(obs.pose);  // its sine and cosine once for the whole build
  collect_near_edges(path, frame);
  scan_to_points(obs.ranges, state.subspan(0, spec_.sectors));
  find_point_runs();
  add_lane_to_sectors(spec_.laser, wedges_, lane_edges_, state.subspan(0, spec_.sectors));
  update_motion(obs, frame, state.subspan(0, spec_.sectors), state);
  float* free_s = state.data() + spec_.free_length_offset();
  float* free_b = free_s + spec_.tentacles.n;
  update_reference_free_lengths();
  for (int k = 0; k < spec_.tentacles.n; ++k) {
    const ZoneFreeLengths& f = reference_lengths_[k];
    free_s[k] = static_cast<float>(f.collision / spec_.zones.collision.length);
    free_b[k] = static_cast<float>(f.warning / spec_.zones.warning.length);
  }

  // S_o and S_edge from the projection onto the path.
  projection_ = path.project(obs.pose.position());
  const double half = 0.5 * path.aisle_width();
  // sin and cos of the heading error theta - phi, phi the path's direction
  // (its unit tangent is (cos phi, sin phi)), by the angle-difference identities.
  const Vec2 t = projection_.tangent;
  float* ego = state.data() + spec_.ego_offset();
  ego[0] = clampf(obs.speed / spec_.speed_max, -2.0, 2.0);
  ego[1] = static_cast<float>(frame.s * t.x - frame.c * t.y);
  ego[2] = static_cast<float>(frame.c * t.x + frame.s * t.y);
  ego[3] = clampf(projection_.lateral / half, -2.0, 2.0);
  ego[4] = clampf((half - projection_.lateral) / path.aisle_width(), -1.0, 2.0);
  ego[5] = clampf((half + projection_.lateral) / path.aisle_width(), -1.0, 2.0);

  // xi_target: p_target and p'_target in the body frame.
  const double goal = obs.goal_s < 0 ? path.length() : std::min(obs.goal_s, path.length());
  const double s_target = std::min(projection_.s + spec_.lookahead, goal);
  const Vec2 target = frame.of(path.point_at(s_target));
  const Vec2 next = frame.of(path.point_at(s_target + spec_.next_gap));
  const double scale = 1.0 / spec_.lookahead;
  ego[6] = clampf(target.x * scale, -2.0, 2.0);
  ego[7] = clampf(target.y * scale, -2.0, 2.0);
  ego[8] = clampf(next.x * scale, -2.0, 2.0);
  ego[9] = clampf(next.y * scale, -2.0, 2.0);
  return Status::Ok();
}

}  // namespace agv
