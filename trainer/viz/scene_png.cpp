#include "viz/scene_png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "files/atomic_file.hpp"
#include "agv/kinematics.hpp"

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
    const Pose2 p = drive_arc(start, curvature, length * i / n);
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

namespace {

struct Canvas {
  cv::Mat img;
  Frame f;
};

// A blank image framing the aisle and everything drawn on it, plus a margin
// and room for the title and legend.
Canvas blank_canvas(const sim::Environment& env, const std::vector<TrajectoryLayer>& layers, const SceneOptions& opts) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto grow = [&](Vec2 p, double r) {
    x0 = std::min(x0, p.x - r), x1 = std::max(x1, p.x + r), y0 = std::min(y0, p.y - r), y1 = std::max(y1, p.y + r);
  };
  for (const Segment& e : env.path().edges()) grow(e.a, 0.0), grow(e.b, 0.0);
  for (const auto& o : env.obstacles()) grow(o.circle.center, o.circle.radius);
  for (const auto& l : layers)
    for (const Pose2& p : l.poses) grow(p.position(), 0.5);
  // Movers may leave the aisle (a person walking on): the picture keeps to
  // the aisle and what the AGV drove, and clips them.
  // A route across a map would make a huge picture: at most 2400 pixels a side.
  const double margin = env.map() ? 2.0 : 0.4;
  const double ppm = std::min(opts.pixels_per_metre, 2400.0 / std::max(1.0, std::max(x1 - x0, y1 - y0) + 2.0 * margin));
  const double header = (26.0 + 22.0 * static_cast<double>(layers.size())) / ppm;
  x0 -= margin, y0 -= margin, x1 += margin, y1 += margin + header;
  return {cv::Mat(static_cast<int>(std::ceil((y1 - y0) * ppm)), static_cast<int>(std::ceil((x1 - x0) * ppm)), CV_8UC3,
                  cv::Scalar(250, 250, 250)),
          Frame{x0, y1, ppm}};
}

void draw_aisle(Canvas& c, const sim::Environment& env) {
  if (const maps::MapWorld* map = env.map()) {
    // The map's walls, and the lane (only lines on the floor) in light grey.
    for (const Segment& w : map->walls()) cv::line(c.img, c.f(w.a), c.f(w.b), {30, 30, 30}, 2, cv::LINE_AA);
    for (const Segment& e : env.path().edges()) cv::line(c.img, c.f(e.a), c.f(e.b), {200, 200, 200}, 1, cv::LINE_AA);
  } else {
    for (const Segment& e : env.path().edges()) cv::line(c.img, c.f(e.a), c.f(e.b), {30, 30, 30}, 3, cv::LINE_AA);
  }
  std::vector<cv::Point> path;
  for (Vec2 p : env.path().points()) path.push_back(c.f(p));
  cv::polylines(c.img, path, false, {160, 160, 160}, 1, cv::LINE_AA);
  cv::drawMarker(c.img, c.f(env.path().point_at(env.goal_s())), {0, 120, 0}, cv::MARKER_CROSS, 18, 2);
}

void draw_movers(Canvas& c, const sim::EnvConfig& cfg, const std::vector<Circle>& obstacles, const std::vector<Pose2>& agvs) {
  for (const Circle& o : obstacles)
    cv::circle(c.img, c.f(o.center), static_cast<int>(o.radius * c.f.ppm), {120, 120, 120}, cv::FILLED, cv::LINE_AA);
  for (const Pose2& a : agvs) draw_body(c.img, c.f, cfg.body, a, {80, 80, 80}, 2);
}

// Each mover's track over the recorded frames, from light (start) to dark (end).
void draw_tracks(Canvas& c, const std::vector<eval::SceneFrame>& frames) {
  for (std::size_t t = 1; t < frames.size(); ++t) {
    const double shade = 200.0 - 170.0 * static_cast<double>(t) / static_cast<double>(frames.size());
    const cv::Scalar color(shade, shade, 255.0 - 0.5 * shade);
    for (std::size_t i = 0; i < frames[t].obstacles.size() && i < frames[t - 1].obstacles.size(); ++i)
      cv::line(c.img, c.f(frames[t - 1].obstacles[i].center), c.f(frames[t].obstacles[i].center), color, 2, cv::LINE_AA);
    for (std::size_t i = 0; i < frames[t].agvs.size() && i < frames[t - 1].agvs.size(); ++i)
      cv::line(c.img, c.f(frames[t - 1].agvs[i].position()), c.f(frames[t].agvs[i].position()), color, 2, cv::LINE_AA);
  }
}

void draw_trajectory(Canvas& c, const sim::EnvConfig& cfg, const TrajectoryLayer& l, int& legend_y) {
  if (l.poses.empty()) return;
  std::vector<cv::Point> pts;
  for (const Pose2& p : l.poses) pts.push_back(c.f(p.position()));
  cv::polylines(c.img, pts, false, l.color, 2, cv::LINE_AA);
  draw_body(c.img, c.f, cfg.body, l.poses.front(), l.color, 1);
  draw_body(c.img, c.f, cfg.body, l.poses.back(), l.color, 2);
  cv::line(c.img, {10, legend_y - 5}, {40, legend_y - 5}, l.color, 2, cv::LINE_AA);
  cv::putText(c.img, l.label, {48, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.5, l.color, 1, cv::LINE_AA);
  legend_y += 22;
}

}  // namespace

cv::Mat render_scene(const sim::Environment& env, const std::vector<TrajectoryLayer>& layers,
                     const std::vector<eval::FanSnapshot>& fans, const SceneOptions& opts,
                     const std::vector<eval::SceneFrame>& frames) {
  Canvas c = blank_canvas(env, layers, opts);
  cv::Mat& img = c.img;
  const Frame& f = c.f;
  const double ppm = opts.pixels_per_metre;
  draw_aisle(c, env);

  // Obstacles and other AGVs at their start, with where they were heading.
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
  if (!frames.empty()) {
    draw_tracks(c, frames);
    for (const Circle& o : frames.back().obstacles) cv::circle(img, f(o.center), static_cast<int>(o.radius * ppm), {90, 90, 200}, 2, cv::LINE_AA);
    for (const Pose2& a : frames.back().agvs) draw_body(img, f, env.config().body, a, {90, 90, 200}, 2);
  }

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

  int legend_y = 44;
  for (const auto& l : layers) draw_trajectory(c, env.config(), l, legend_y);
  if (!opts.title.empty())
    cv::putText(img, opts.title, {10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {20, 20, 20}, 1, cv::LINE_AA);
  return img;
}

cv::Mat render_moment(const sim::Environment& initial, const eval::EpisodeRecord& rec, std::size_t t, const SceneOptions& opts) {
  // Framed on the whole episode, so every frame of a video has one size.
  const TrajectoryLayer whole{"AGV", rec.trajectory, layer_color(0)};
  Canvas c = blank_canvas(initial, {whole}, opts);
  draw_aisle(c, initial);
  if (t < rec.frames.size()) draw_movers(c, initial.config(), rec.frames[t].obstacles, rec.frames[t].agvs);
  const std::size_t n = std::min(t + 1, rec.trajectory.size());
  int legend_y = 44;
  draw_trajectory(c, initial.config(), {"AGV", std::vector<Pose2>(rec.trajectory.begin(), rec.trajectory.begin() + static_cast<std::ptrdiff_t>(n)),
                                        layer_color(0)},
                  legend_y);
  char clock[32];
  std::snprintf(clock, sizeof clock, "  t = %.1f s", initial.config().dt * static_cast<double>(t));
  cv::putText(c.img, opts.title + clock, {10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {20, 20, 20}, 1, cv::LINE_AA);
  return c.img;
}

Status write_video(const std::string& path, const sim::Environment& initial, const eval::EpisodeRecord& rec, const SceneOptions& opts) {
  if (path.size() < 5 || path.substr(path.size() - 4) != ".avi")
    return {StatusCode::invalid_argument, "video '" + path + "': give a .avi file (MJPG, written without external codecs)"};
  if (rec.frames.empty()) return {StatusCode::invalid_argument, "video '" + path + "': the episode was not recorded with frames"};
  const cv::Mat first = render_moment(initial, rec, 0, opts);
  // Written beside the target and renamed into place: no half video under its name.
  const std::string partial = path + ".partial.avi";
  try {
    cv::VideoWriter out(partial, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 1.0 / initial.config().dt, first.size());
    if (!out.isOpened()) return {StatusCode::io_error, "cannot write video '" + path + "'"};
    out.write(first);
    for (std::size_t t = 1; t < rec.frames.size(); ++t) out.write(render_moment(initial, rec, t, opts));
  } catch (const cv::Exception& e) {
    std::remove(partial.c_str());
    return {StatusCode::io_error, "cannot write video '" + path + "': " + e.what()};
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    return {StatusCode::io_error, "cannot write video '" + path + "'"};
  }
  return Status::Ok();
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
