#include "agv/scan_resampler.hpp"

#include <algorithm>
#include <cmath>

#include "agv/geometry.hpp"

namespace agv {
namespace {

// Angle of a point in a scanner frame at `mount` (x, y, yaw), in (-pi, pi].
double bearing(Vec2 p, double x, double y, double yaw) { return wrap_angle(std::atan2(p.y - y, p.x - x) - yaw); }

bool in_field(const ScannerInfo& s, double a) {
  const double first = std::min(s.angle_min, s.angle(s.beams - 1)), last = std::max(s.angle_min, s.angle(s.beams - 1));
  const double half = 0.5 * std::abs(s.angle_increment);
  // A field of 2 pi or more sees every bearing; else compare on the circle.
  if (last - first + 2 * half >= 2 * M_PI) return true;
  const double d = wrap_angle(a - first - (last - first) / 2);
  return std::abs(d) <= (last - first) / 2 + half;
}

std::string field_error(const ScannerInfo& s, const std::string& what) { return "scanner '" + s.name + "': " + what; }

}  // namespace

Status ScannerInfo::validate() const {
  for (double v : {x, y, yaw, angle_min, angle_increment, range_min})
    if (!std::isfinite(v)) return {StatusCode::invalid_argument, field_error(*this, "mount, angles and range_min must be finite")};
  if (beams < 1 || beams > 65536) return {StatusCode::invalid_argument, field_error(*this, "beams must be in [1, 65536]")};
  if (angle_increment == 0.0 && beams > 1) return {StatusCode::invalid_argument, field_error(*this, "angle_increment is 0")};
  if (std::abs(angle_increment) * (beams - 1) > 2 * M_PI + 1e-6)
    return {StatusCode::invalid_argument, field_error(*this, "its beams span more than a full turn")};
  if (!(range_min >= 0.0) || !(range_max > range_min)) return {StatusCode::invalid_argument, field_error(*this, "needs 0 <= range_min < range_max")};
  return Status::Ok();
}

Result<ScanResampler> ScanResampler::create(const LaserConfig& model_laser, std::vector<ScannerInfo> scanners, UnseenRule unseen) {
  AGV_RETURN_IF_ERROR(model_laser.validate());
  if (scanners.empty()) return Status{StatusCode::invalid_argument, "no scanners"};
  for (const ScannerInfo& s : scanners) AGV_RETURN_IF_ERROR(s.validate());
  ScanResampler r;
  r.model_ = model_laser;
  r.step_ = model_laser.beams > 1 ? (model_laser.angle_max - model_laser.angle_min) / (model_laser.beams - 1) : 1.0;
  r.rule_ = unseen;
  for (const ScannerInfo& s : scanners) {
    std::vector<float> c(static_cast<std::size_t>(s.beams)), sn(c.size());
    for (int i = 0; i < s.beams; ++i) c[i] = static_cast<float>(std::cos(s.yaw + s.angle(i))), sn[i] = static_cast<float>(std::sin(s.yaw + s.angle(i)));
    r.cos_.push_back(std::move(c));
    r.sin_.push_back(std::move(sn));
  }
  r.scanners_ = std::move(scanners);
  const Vec2 o = model_laser.mount;
  for (int i = 0; i < model_laser.beams; ++i) {
    const double a = model_laser.mount_yaw + model_laser.angle(i);
    bool seen_near = false, seen_far = false;
    for (const ScannerInfo& s : r.scanners_) {
      for (const double d : {1.0, model_laser.range_max}) {
        const Vec2 q = o + d * Vec2{std::cos(a), std::sin(a)};
        const bool sees = in_field(s, bearing(q, s.x, s.y, s.yaw)) && std::hypot(q.x - s.x, q.y - s.y) >= s.range_min;
        (d == 1.0 ? seen_near : seen_far) |= sees;
      }
    }
    if (!(seen_near && seen_far)) r.unseen_.push_back(i);
  }
  return r;
}

void ScanResampler::cover(double lo, double hi, float range, std::span<float> out) const {
  const int n = model_.beams;
  const double step = step_;
  if (hi < model_.angle_min - 0.5 * step || lo > model_.angle_max + 0.5 * step) return;
  const int first = std::clamp(static_cast<int>(std::lround((lo - model_.angle_min) / step)), 0, n - 1);
  const int last = std::clamp(static_cast<int>(std::lround((hi - model_.angle_min) / step)), 0, n - 1);
  for (int k = first; k <= last; ++k) {
    float& o = out[k];
    // NaN (not yet seen) < any reading; a return beats "no return" (+inf).
    if (std::isnan(o) || range < o) o = range;
  }
}

Status ScanResampler::resample(std::span<const LaserScan> scans, std::span<float> out) const {
  if (out.size() != static_cast<std::size_t>(model_.beams))
    return {StatusCode::invalid_argument, "resample: out holds " + std::to_string(out.size()) + " ranges, the model's scanner has " +
                                              std::to_string(model_.beams)};
  if (scans.size() != scanners_.size())
    return {StatusCode::invalid_argument, "got " + std::to_string(scans.size()) + " scans for " + std::to_string(scanners_.size()) + " scanners"};
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const ScannerInfo& s = scanners_[k];
    const LaserScan& m = scans[k];
    if (m.ranges.size() != static_cast<std::size_t>(s.beams))
      return {StatusCode::invalid_argument, field_error(s, "ranges holds " + std::to_string(m.ranges.size()) + " beams, expected " + std::to_string(s.beams))};
    // Drivers round: a thousandth of the increment is the same scanner.
    const double tol = 1e-3 * std::abs(s.angle_increment) + 1e-9;
    if (std::abs(m.angle_min - s.angle_min) > tol) return {StatusCode::invalid_argument, field_error(s, "angle_min differs from its configuration")};
    if (std::abs(m.angle_increment - s.angle_increment) > tol)
      return {StatusCode::invalid_argument, field_error(s, "angle_increment differs from its configuration")};
  }
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::fill(out.begin(), out.end(), nan);
  const Vec2 o = model_.mount;
  const double yaw = model_.mount_yaw;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const ScannerInfo& s = scanners_[k];
    const double half = 0.5 * std::abs(s.angle_increment);
    for (int i = 0; i < s.beams; ++i) {
      const float r = scans[k].ranges[i];
      if (std::isnan(r) || r < s.range_min) continue;  // invalid: leaves its beams unknown
      const bool free = r >= s.range_max;
      // A return, or for no return the far end of the beam: the direction it cleared.
      const double d = free ? std::min(s.range_max, model_.range_max) : r;
      const Vec2 p{s.x + d * cos_[k][i], s.y + d * sin_[k][i]};
      const Vec2 v = p - o;
      const double rho = norm(v);
      if (rho < 1e-6) continue;
      const double a = wrap_angle(std::atan2(v.y, v.x) - yaw);
      // The beam's footprint, half an increment either side, as wide seen from here.
      const double h = half * d / rho;
      cover(a - h, a + h, free ? inf : static_cast<float>(rho), out);
    }
  }
  if (rule_ == UnseenRule::free)
    for (int i : unseen_) out[i] = inf;
  return Status::Ok();
}

}  // namespace agv
