#include "viz/scene_png.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "files/atomic_file.hpp"
#include "sim/kinematics.hpp"

namespace agv::viz {
namespace {

// World metres -> image pixels (y up in the world, down in the image).
struct Frame {
  double x0, y1, ppm;
  cv::Point operator()(Vec2 p) const {
    return {static_cast<int>(std::lround((p.x - x0) * ppm)), static_cast<int>(std::lround((y1 - p.y) * ppm))};
  }
};

cv::Scalar zone_color(ZoneClass z) {
  switch (z) {
    case ZoneClass::clear: return {60, 180, 60};
    case ZoneClass::warning_obstacle: return {0, 200, 230};
    case ZoneClass::warning_edge: return {0, 140, 255};
    case ZoneClass::collision: return {40, 40, 220};
  }
  return {0, 0, 0};
}

std::vector<cv::Point> arc_points(const Frame& f, const Pose2& start, double curvature, double length, double offset) {
  std::vector<cv::Point> pts;
  const int n = 24;
  for (int i = 0; i <= n; ++i) {
    const Pose2 p = sim::drive_arc(start, curvature, length * i / n);
    pts.push_back(f(p.position() + offset * Vec2{-std::sin(p.theta), std::cos(p.theta)}));
  }
  return pts;
}

void draw_body(cv::Mat& img, const Frame& f, const sim::Footprint& body, const Pose2& pose, cv::Scalar color, int thickness) {
  std::vector<cv::Point> corners;
  for (const Segment& s : body.sides(pose)) corners.push_back(f(s.a));
  cv::polylines(img, corners, true, color, thickness, cv::LINE_AA);
}

}  // namespace

cv::Scalar layer_color(int i) {
  static const cv::Scalar palette[] = {{200, 60, 20}, {30, 120, 230}, {150, 50, 150}, {20, 150, 150}, {90, 90, 90}};
  return palette[static_cast<std::size_t>(i) % std::size(palette)];
}

cv::Mat render_scene(const sim::Environment& env, const std::vector<TrajectoryLayer>& layers,
                     const std::vector<eval::FanSnapshot>& fans, const SceneOptions& opts) {
  // Bounds: the aisle edges and everything drawn, plus a margin.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto grow = [&](Vec2 p, double r) {
    x0 = std::min(x0, p.x - r), x1 = std::max(x1, p.x + r), y0 = std::min(y0, p.y - r), y1 = std::max(y1, p.y + r);
  };
  for (const Segment& e : env.path().edges()) grow(e.a, 0.0), grow(e.b, 0.0);
  for (const auto& o : env.obstacles()) grow(o.circle.center, o.circle.radius);
  for (const auto& l : layers)
    for (const Pose2& p : l.poses) grow(p.position(), 0.5);
  const double margin = 0.4, ppm = opts.pixels_per_metre;
  const double header = (26.0 + 22.0 * static_cast<double>(layers.size())) / ppm;  // title and legend
  x0 -= margin, y0 -= margin, x1 += margin, y1 += margin + header;
  const Frame f{x0, y1, ppm};
  cv::Mat img(static_cast<int>(std::ceil((y1 - y0) * ppm)), static_cast<int>(std::ceil((x1 - x0) * ppm)), CV_8UC3,
              cv::Scalar(250, 250, 250));

  // Aisle edges, path, goal.
  for (const Segment& e : env.path().edges()) cv::line(img, f(e.a), f(e.b), {30, 30, 30}, 3, cv::LINE_AA);
  std::vector<cv::Point> path;
  for (Vec2 p : env.path().points()) path.push_back(f(p));
  cv::polylines(img, path, false, {160, 160, 160}, 1, cv::LINE_AA);
  const Vec2 goal = env.path().point_at(env.goal_s());
  cv::drawMarker(img, f(goal), {0, 120, 0}, cv::MARKER_CROSS, 18, 2);

  // Obstacles and other AGVs at their start.
  for (const auto& o : env.obstacles()) {
    cv::circle(img, f(o.circle.center), static_cast<int>(o.circle.radius * ppm), {120, 120, 120}, cv::FILLED, cv::LINE_AA);
    const sim::ObstacleMotion& m = o.motion;
    if (m.velocity.x != 0 || m.velocity.y != 0)
      cv::arrowedLine(img, f(o.circle.center), f(o.circle.center + 2.0 * m.velocity), {0, 0, 0}, 2, cv::LINE_AA);
    Vec2 from = o.circle.center;  // its waypoints, as a thin line ending in an arrow
    for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
      if (i + 1 < m.waypoints.size()) cv::line(img, f(from), f(m.waypoints[i]), {60, 60, 60}, 1, cv::LINE_AA);
      else cv::arrowedLine(img, f(from), f(m.waypoints[i]), {60, 60, 60}, 1, cv::LINE_AA, 0, 0.05);
      from = m.waypoints[i];
    }
  }
  for (const auto& a : env.other_agvs()) draw_body(img, f, env.config().body, a.pose, {80, 80, 80}, 2);

  // Tentacle fans: each arc coloured by class; the chosen one with its D_s band.
  const ZoneConfig& z = env.config().zones;
  for (const auto& fan : fans) {
    for (std::size_t k = 0; k < fan.curvatures.size(); ++k) {
      const auto pts = arc_points(f, fan.pose, fan.curvatures[k], z.collision.length, 0.0);
      cv::polylines(img, pts, false, zone_color(fan.classes[k]), 1, cv::LINE_AA);
    }
    if (fan.chosen >= 0 && fan.chosen < static_cast<int>(fan.curvatures.size())) {
      const double kappa = fan.curvatures[fan.chosen];
      auto band = arc_points(f, fan.pose, kappa, z.collision.length, 0.5 * z.collision.width);
      auto other = arc_points(f, fan.pose, kappa, z.collision.length, -0.5 * z.collision.width);
      band.insert(band.end(), other.rbegin(), other.rend());
      cv::Mat overlay = img.clone();
      cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{band}, zone_color(fan.classes[fan.chosen]), cv::LINE_AA);
      cv::addWeighted(overlay, 0.35, img, 0.65, 0.0, img);
    }
  }

  // Trajectories with the body at start and end, and a legend.
  int legend_y = 44;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const auto& l = layers[i];
    if (l.poses.empty()) continue;
    std::vector<cv::Point> pts;
    for (const Pose2& p : l.poses) pts.push_back(f(p.position()));
    cv::polylines(img, pts, false, l.color, 2, cv::LINE_AA);
    draw_body(img, f, env.config().body, l.poses.front(), l.color, 1);
    draw_body(img, f, env.config().body, l.poses.back(), l.color, 2);
    cv::line(img, {10, legend_y - 5}, {40, legend_y - 5}, l.color, 2, cv::LINE_AA);
    cv::putText(img, l.label, {48, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.5, l.color, 1, cv::LINE_AA);
    legend_y += 22;
  }
  if (!opts.title.empty())
    cv::putText(img, opts.title, {10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {20, 20, 20}, 1, cv::LINE_AA);
  return img;
}

Status write_png(const std::string& path, const cv::Mat& image) {
  std::vector<unsigned char> png;
  try {
    if (!cv::imencode(".png", image, png)) return {StatusCode::io_error, "cannot encode PNG '" + path + "'"};
  } catch (const cv::Exception& e) {
    return {StatusCode::io_error, "cannot encode PNG '" + path + "': " + e.what()};
  }
  return files::write_file_atomic(path, {reinterpret_cast<const char*>(png.data()), png.size()});
}

}  // namespace agv::viz
