#include "agv/lane_returns.hpp"

#include <algorithm>
#include <cmath>

namespace agv {
namespace {

// Distance from the origin to the nearest point of segment a + u ab
// (u in [0, 1]) inside the wedge; a negative value when none lies inside.
double nearest_in_wedge(Vec2 a, Vec2 ab, const SectorWedge& w) {
  double u0 = 0.0, u1 = 1.0;
  // Keeps the u with c0 + u c1 >= 0 (one side of a wedge's boundary ray).
  auto keep = [&](double c0, double c1) {
    if (std::abs(c1) < 1e-15) {
      if (c0 < 0.0) u0 = 2.0;  // wholly outside
      return;
    }
    const double u = -c0 / c1;
    if (c1 > 0.0) u0 = std::max(u0, u);
    else u1 = std::min(u1, u);
  };
  keep(cross(w.from, a), cross(w.from, ab));  // left of `from`
  keep(cross(a, w.to), cross(ab, w.to));      // right of `to`
  if (u0 > u1) return -1.0;
  const double u = std::clamp(-dot(a, ab) / dot(ab, ab), u0, u1);
  return norm(a + u * ab);
}

}  // namespace

std::vector<SectorWedge> sector_wedges(const LaserConfig& laser, int sectors) {
  std::vector<SectorWedge> wedges;
  const int beams = laser.beams;
  for (int k = 0; k < sectors; ++k) {
    // First and last beam of sector k: the i with i * sectors / beams == k.
    const int first = static_cast<int>((static_cast<long>(k) * beams + sectors - 1) / sectors);
    const int last = static_cast<int>((static_cast<long>(k + 1) * beams + sectors - 1) / sectors) - 1;
    if (last < first) continue;
    const double lo = laser.mount_yaw + laser.angle(first), hi = laser.mount_yaw + laser.angle(last);
    const int pieces = std::max(1, static_cast<int>(std::ceil((hi - lo) / (0.5 * M_PI))));
    for (int p = 0; p < pieces; ++p)
      wedges.push_back({k, direction(lo + (hi - lo) * p / pieces), direction(lo + (hi - lo) * (p + 1) / pieces)});
  }
  return wedges;
}

void add_lane_to_sectors(const LaserConfig& laser, std::span<const SectorWedge> wedges, std::span<const Segment> edges,
                         std::span<float> sector_min) {
  const Vec2 origin = laser.mount;
  for (const Segment& e : edges) {
    const double closest = distance_to_segment(origin, e) / laser.range_max;
    if (closest >= 1.0) continue;
    const Vec2 a = e.a - origin, ab = e.b - e.a;
    if (dot(ab, ab) < 1e-18) continue;
    for (const SectorWedge& w : wedges) {
      float& m = sector_min[static_cast<std::size_t>(w.sector)];
      if (closest >= m) continue;  // cannot lower this sector's minimum
      const double d = nearest_in_wedge(a, ab, w);
      if (d >= 0.0) m = std::min(m, static_cast<float>(d / laser.range_max));
    }
  }
}

}  // namespace agv
