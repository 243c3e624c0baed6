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
cv::Mat render_scene(const sim::Environment& env, const std::vector<TrajectoryLayer>& layers,
                     const std::vector<eval::FanSnapshot>& fans, const SceneOptions& opts = {});

// Writes a PNG; a clear status when the file cannot be written.
Status write_png(const std::string& path, const cv::Mat& image);

// A distinct colour per layer index.
cv::Scalar layer_color(int i);

}  // namespace agv::viz
