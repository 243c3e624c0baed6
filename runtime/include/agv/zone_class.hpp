#pragma once
// The r^D term of the paper's eq. (4): the class of a chosen tentacle by what
// its zones touch. The printed cases overlap; DESIGN.md fixes the precedence:
//   D_s hits an obstacle or an edge -> -1.5 (collision)
//   else D_b hits an edge           -> -0.1 (warning_edge)
//   else D_b hits an obstacle       ->  0   (warning_obstacle)
//   else                            -> +1   (clear)
namespace agv {

enum class ZoneClass { clear, warning_obstacle, warning_edge, collision };

struct ZoneContacts {
  bool collision_obstacle = false;  // D_s n D_obs != 0
  bool collision_edge = false;      // D_s n D_edge != 0
  bool warning_obstacle = false;    // D_b n D_obs != 0
  bool warning_edge = false;        // D_b n D_edge != 0
};

inline ZoneClass classify(const ZoneContacts& c) {
  if (c.collision_obstacle || c.collision_edge) return ZoneClass::collision;
  if (c.warning_edge) return ZoneClass::warning_edge;
  if (c.warning_obstacle) return ZoneClass::warning_obstacle;
  return ZoneClass::clear;
}

// Eq. (4) reward values.
inline double zone_reward(ZoneClass z) {
  switch (z) {
    case ZoneClass::clear: return 1.0;
    case ZoneClass::warning_obstacle: return 0.0;
    case ZoneClass::warning_edge: return -0.1;
    case ZoneClass::collision: return -1.5;
  }
  return 0.0;
}

inline const char* to_string(ZoneClass z) {
  switch (z) {
    case ZoneClass::clear: return "clear";
    case ZoneClass::warning_obstacle: return "warning_obstacle";
    case ZoneClass::warning_edge: return "warning_edge";
    case ZoneClass::collision: return "collision";
  }
  return "unknown";
}

}  // namespace agv
