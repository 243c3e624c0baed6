#pragma once
// Simple line charts drawn with OpenCV: the paper's Fig. 3 (training reward
// per episode with a moving average) and similar series.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace agv::viz {

struct Series {
  std::string label;
  std::vector<double> x, y;
  cv::Scalar color;
  int thickness = 1;
};

struct PlotOptions {
  std::string title, x_label, y_label;
  int width = 900, height = 500;
};

cv::Mat plot_lines(const std::vector<Series>& series, const PlotOptions& opts);
// Tick values for an axis over [lo, hi]: the multiples within it of a round
// step (1, 2 or 5 times a power of ten), the step that gives nearest `about`
// ticks. Empty for an empty or non-finite range.
std::vector<double> axis_ticks(double lo, double hi, int about = 5);
std::vector<double> moving_average(const std::vector<double>& y, int window);

}  // namespace agv::viz
