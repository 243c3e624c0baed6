#pragma once
// Planar vectors and poses. World frame: x along the aisle, y to the left,
// theta counter-clockwise from +x. Body frame: x forward, y left, origin at the
// AGV's centre of mass o (the paper's Fig. 1).
#include <cmath>

namespace agv {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }
inline double norm2(Vec2 a) { return a.x * a.x + a.y * a.y; }
inline Vec2 left_normal(Vec2 a) { return {-a.y, a.x}; }
// The unit vector at `angle` counter-clockwise from +x.
inline Vec2 direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Vec2 position() const { return {x, y}; }
  Vec2 heading() const { return {std::cos(theta), std::sin(theta)}; }
  bool finite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta); }
};

// The body frame of a pose, its rotation worked out once: for taking many
// points into it or out of it.
struct BodyFrame {
  explicit BodyFrame(const Pose2& pose) : origin(pose.position()), c(std::cos(pose.theta)), s(std::sin(pose.theta)) {}
  // World point -> body frame.
  Vec2 of(Vec2 p) const {
    const double dx = p.x - origin.x, dy = p.y - origin.y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  // Body point -> world frame.
  Vec2 world(Vec2 p) const { return {origin.x + c * p.x - s * p.y, origin.y + s * p.x + c * p.y}; }
  Vec2 origin;
  double c, s;
};

// World point -> body frame of `pose`.
inline Vec2 to_body(const Pose2& pose, Vec2 p) { return BodyFrame(pose).of(p); }

// Body point of `pose` -> world frame.
inline Vec2 to_world(const Pose2& pose, Vec2 p) { return BodyFrame(pose).world(p); }

// Angle wrapped into [-pi, pi).
inline double wrap_angle(double a) {
  constexpr double two_pi = 2.0 * M_PI;
  a = std::fmod(a + M_PI, two_pi);
  if (a < 0) a += two_pi;
  return a - M_PI;
}

}  // namespace agv
