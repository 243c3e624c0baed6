#include "agv/state_spec.hpp"

#include <cstdio>
#include <string>

#include "agv/fnv1a.hpp"

namespace agv {
namespace {

void append(std::string& out, const char* key, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s=%.9g;", key, v);
  out += buf;
}

}  // namespace

Status LaserConfig::validate() const {
  if (beams < 1 || beams > 8192) return {StatusCode::invalid_argument, "laser beams must be in [1, 8192]"};
  if (!(angle_max >= angle_min) || angle_max - angle_min > 2.0 * M_PI + 1e-9)
    return {StatusCode::invalid_argument, "laser angles must satisfy angle_min <= angle_max <= angle_min + 2 pi"};
  if (!(range_min >= 0.0) || !(range_max > range_min) || !std::isfinite(range_max))
    return {StatusCode::invalid_argument, "laser ranges must satisfy 0 <= range_min < range_max < inf"};
  if (!(blind_share >= 0.0 && blind_share <= 1.0)) return {StatusCode::invalid_argument, "laser blind_share must be in [0, 1]"};
  return Status::Ok();
}

Status StateSpec::validate() const {
  if (Status s = laser.validate(); !s.ok()) return s;
  if (Status s = tentacles.validate(); !s.ok()) return s;
  if (Status s = zones.validate(); !s.ok()) return s;
  if (sectors < 1 || sectors > laser.beams)
    return {StatusCode::invalid_argument, "sectors must be in [1, beams]"};
  if (!(speed_max > 0) || !(lookahead > 0) || !(next_gap > 0))
    return {StatusCode::invalid_argument, "speed_max, lookahead and next_gap must be positive"};
  if (version < 1 || version > kLatestVersion)
    return {StatusCode::invalid_argument, "state spec version " + std::to_string(version) + " is not 1 or 2"};
  if (!(rate_scale > 0) || !(max_gap > 0)) return {StatusCode::invalid_argument, "rate_scale and max_gap must be positive"};
  return Status::Ok();
}

std::string StateSpec::describe() const {
  std::string d = "agv-state;";
  append(d, "version", version);
  append(d, "laser.angle_min", laser.angle_min);
  append(d, "laser.angle_max", laser.angle_max);
  append(d, "laser.beams", laser.beams);
  append(d, "laser.range_min", laser.range_min);
  append(d, "laser.range_max", laser.range_max);
  append(d, "laser.mount_x", laser.mount.x);
  append(d, "laser.mount_y", laser.mount.y);
  append(d, "laser.mount_yaw", laser.mount_yaw);
  append(d, "sectors", sectors);
  append(d, "tentacles.r_min", tentacles.r_min);
  append(d, "tentacles.rho", tentacles.rho);
  append(d, "tentacles.n", tentacles.n);
  append(d, "zones.collision.width", zones.collision.width);
  append(d, "zones.collision.length", zones.collision.length);
  append(d, "zones.warning.width", zones.warning.width);
  append(d, "zones.warning.length", zones.warning.length);
  append(d, "speed_max", speed_max);
  append(d, "lookahead", lookahead);
  append(d, "next_gap", next_gap);
  if (version >= 2) {  // v1's text (and hash) stay exactly as they were
    append(d, "motion.rate_scale", rate_scale);
    append(d, "motion.max_gap", max_gap);
  }
  return d;
}

std::uint64_t StateSpec::hash() const { return fnv1a64(describe()); }

std::string hash_to_hex(std::uint64_t h) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::optional<StateSpec> StateSpec::version_with_hash(const std::string& hash_hex) const {
  for (int v = 1; v <= kLatestVersion; ++v)
    if (hash_hex == hash_to_hex(with_version(v).hash())) return with_version(v);
  return std::nullopt;
}

}  // namespace agv
