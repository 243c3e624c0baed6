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
std::vector<double> moving_average(const std::vector<double>& y, int window);

}  // namespace agv::viz
