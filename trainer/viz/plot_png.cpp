#include "viz/plot_png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace agv::viz {

std::vector<double> moving_average(const std::vector<double>& y, int window) {
  std::vector<double> out(y.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    sum += y[i];
    if (i >= static_cast<std::size_t>(window)) sum -= y[i - window];
    out[i] = sum / static_cast<double>(std::min<std::size_t>(i + 1, window));
  }
  return out;
}

std::vector<double> axis_ticks(double lo, double hi, int about) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo) || about < 1) return ticks;
  const double magnitude = std::pow(10.0, std::floor(std::log10((hi - lo) / about)));
  double step = magnitude;
  long best = -1;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    const double candidate = m * magnitude;
    const long count = static_cast<long>(std::floor(hi / candidate) - std::ceil(lo / candidate)) + 1;
    if (best < 0 || std::abs(count - about) < std::abs(best - about)) step = candidate, best = count;
  }
  // By index, not by adding steps: k * step lands on the round values (and
  // one on an end of the range counts, whatever the rounding of lo / step).
  const auto first = static_cast<long>(std::ceil(lo / step - 1e-9)), last = static_cast<long>(std::floor(hi / step + 1e-9));
  for (long k = first; k <= last; ++k) ticks.push_back(static_cast<double>(k) * step);
  return ticks;
}

cv::Mat plot_lines(const std::vector<Series>& series, const PlotOptions& o) {
  cv::Mat img(o.height, o.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, right = 20, top = 50, bottom = 60;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : series)
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      if (std::isfinite(s.y[i])) y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 <= y0) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad, y1 += pad;
  auto px = [&](double x, double y) {
    return cv::Point(left + static_cast<int>((x - x0) / (x1 - x0) * (o.width - left - right)),
                     top + static_cast<int>((y1 - y) / (y1 - y0) * (o.height - top - bottom)));
  };
  // Axes, grid and tick labels at round values.
  char buf[64];
  for (const double y : axis_ticks(y0, y1)) {
    cv::line(img, px(x0, y), px(x1, y), {230, 230, 230}, 1);
    std::snprintf(buf, sizeof buf, "%g", y);
    cv::putText(img, buf, {5, px(x0, y).y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {60, 60, 60}, 1, cv::LINE_AA);
  }
  for (const double x : axis_ticks(x0, x1)) {
    cv::line(img, px(x, y0), px(x, y0) + cv::Point(0, 5), {80, 80, 80}, 1);
    std::snprintf(buf, sizeof buf, "%g", x);
    cv::putText(img, buf, {px(x, y0).x - 10, o.height - bottom + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {60, 60, 60}, 1, cv::LINE_AA);
  }
  cv::rectangle(img, px(x0, y1), px(x1, y0), {80, 80, 80}, 1);
  for (const Series& s : series) {
    std::vector<cv::Point> pts;
    for (std::size_t i = 0; i < s.y.size(); ++i)
      if (std::isfinite(s.y[i])) pts.push_back(px(s.x[i], s.y[i]));
    if (pts.size() > 1) cv::polylines(img, pts, false, s.color, s.thickness, cv::LINE_AA);
  }
  cv::putText(img, o.title, {left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {20, 20, 20}, 1, cv::LINE_AA);
  cv::putText(img, o.x_label, {o.width / 2 - 40, o.height - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {20, 20, 20}, 1, cv::LINE_AA);
  cv::putText(img, o.y_label, {5, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {20, 20, 20}, 1, cv::LINE_AA);
  // The legend in one row above the plot, right-aligned beside the axis
  // label, where it hides no curve; stacked inside the top right when the
  // row would not fit there.
  constexpr double kLegendScale = 0.45;
  constexpr int kSwatch = 30, kGap = 5, kSpacing = 18;
  int baseline = 0, row = 0;
  const int y_label_end = 5 + cv::getTextSize(o.y_label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline).width;
  std::vector<int> widths;
  for (const Series& s : series) {
    widths.push_back(cv::getTextSize(s.label, cv::FONT_HERSHEY_SIMPLEX, kLegendScale, 1, &baseline).width);
    row += kSwatch + kGap + widths.back() + kSpacing;
  }
  const bool in_row = o.width - right - row >= y_label_end + kSpacing;
  int lx = in_row ? o.width - right - row + kSpacing : o.width - 230, ly = in_row ? top - 8 : top + 15;
  for (std::size_t i = 0; i < series.size(); ++i) {
    cv::line(img, {lx, ly - 4}, {lx + kSwatch, ly - 4}, series[i].color, 2, cv::LINE_AA);
    cv::putText(img, series[i].label, {lx + kSwatch + kGap, ly}, cv::FONT_HERSHEY_SIMPLEX, kLegendScale, {30, 30, 30}, 1, cv::LINE_AA);
    if (in_row) lx += kSwatch + kGap + widths[i] + kSpacing;
    else ly += kSpacing;
  }
  return img;
}

}  // namespace agv::viz
