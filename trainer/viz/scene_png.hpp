#pragma once
// Top-down pictures of an episode (OpenCV): the aisle edges, the global path
// and its local goal, obstacles, other AGVs, one or more trajectories and the
// tentacle fan at a few moments, each tentacle coloured by its eq. (4) class:
// green clear, yellow warning (obstacle), orange warning (edge), red collision.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "agv/status.hpp"
#include "eval/episode.hpp"

namespace agv::viz {

struct TrajectoryLayer {
  std::string label;
  std::vector<Pose2> poses;
  cv::Scalar color;  // BGR
};

struct SceneOptions {
  double pixels_per_metre = 90.0;
  std::string title;
};

// `env` is drawn as it was created (obstacles at their start positions).
// `frames` (EpisodeOptions::record_frames), when given, add every mover's
// track, darker as time goes on, and its last position.
cv::Mat render_scene(const sim::Environment& env, const std::vector<TrajectoryLayer>& layers,
                     const std::vector<eval::FanSnapshot>& fans, const SceneOptions& opts = {},
                     const std::vector<eval::SceneFrame>& frames = {});

// The episode as it was after step `t`: movers where they were, the ego's
// trajectory so far and its body (one frame of a video).
cv::Mat render_moment(const sim::Environment& initial, const eval::EpisodeRecord& rec, std::size_t t, const SceneOptions& opts);

// Every step of `rec` (recorded with record_frames) as a video at 10 frames
// per second: MJPG in an .avi file (OpenCV's own writer, no codec needed).
Status write_video(const std::string& path, const sim::Environment& initial, const eval::EpisodeRecord& rec, const SceneOptions& opts);

// Writes a PNG; a clear status when the file cannot be written.
Status write_png(const std::string& path, const cv::Mat& image);

// A distinct colour per layer index.
cv::Scalar layer_color(int i);

}  // namespace agv::viz
