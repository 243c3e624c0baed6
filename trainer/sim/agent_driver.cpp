#include "sim/agent_driver.hpp"

#include <cmath>

namespace agv::sim {

bool protective_field_blocked(const ProtectiveField& f, const Footprint& body, const LaserConfig& laser, std::span<const float> scan,
                              double speed) {
  if (speed <= 0.0) return false;
  const double front = 0.5 * body.length;
  const double reach = front + f.margin + speed * f.dt + speed * speed / (2.0 * f.decel);
  const double half_width = 0.5 * body.width + f.margin;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float r = scan[i];
    if (!std::isfinite(r) || r < laser.range_min) continue;
    const double a = laser.mount_yaw + laser.angle(static_cast<int>(i));
    const double x = laser.mount.x + r * std::cos(a), y = laser.mount.y + r * std::sin(a);
    if (x >= front && x <= reach && std::abs(y) <= half_width) return true;
  }
  return false;
}

}  // namespace agv::sim
