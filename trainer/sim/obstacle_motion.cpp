#include "sim/obstacle_motion.hpp"

#include <cmath>

namespace agv::sim {

Vec2 ObstacleMotion::position_at(Vec2 start, double t) const {
  const double moving = t - start_time;
  if (moving <= 0.0) return start;
  if (waypoints.empty()) return start + moving * velocity;
  // Along start -> w0 -> w1 ... (-> start again when looping).
  std::vector<Vec2> route{start};
  route.insert(route.end(), waypoints.begin(), waypoints.end());
  if (loop) route.push_back(start);
  double length = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) length += norm(route[i] - route[i - 1]);
  if (length <= 0.0) return start;
  double d = speed * moving;
  if (loop) d = std::fmod(d, length);
  for (std::size_t i = 1; i < route.size(); ++i) {
    const double seg = norm(route[i] - route[i - 1]);
    if (d <= seg && seg > 0.0) return route[i - 1] + (d / seg) * (route[i] - route[i - 1]);
    d -= seg;
  }
  return route.back();
}

}  // namespace agv::sim
