#include "viz/validation_curves.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "viz/plot_png.hpp"
#include "viz/scene_png.hpp"

namespace agv::viz {
namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

int column_of(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

Result<ValidationCurve> read_validation_curve(const std::string& path, const std::string& label) {
  std::ifstream in(path);
  if (!in) return Status{StatusCode::io_error, "cannot read '" + path + "'"};
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split_csv_line(line);
  const int wall = column_of(header, "wall_s"), success = column_of(header, "eval_success");
  if (wall < 0 || success < 0) return Status{StatusCode::parse_error, path + ": not a metrics.csv (no wall_s and eval_success columns)"};
  ValidationCurve curve{label, {}, {}};
  for (int row = 2; std::getline(in, line); ++row) {
    const std::vector<std::string> cells = split_csv_line(line);
    double v[2];
    const int cols[2] = {wall, success};
    for (int k = 0; k < 2; ++k) {
      const std::string cell = cols[k] < static_cast<int>(cells.size()) ? cells[cols[k]] : "";
      char* end = nullptr;
      v[k] = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0' || !std::isfinite(v[k]))
        return Status{StatusCode::parse_error, path + ":" + std::to_string(row) + ": " + header[cols[k]] + " '" + cell + "' is not a finite number"};
    }
    curve.wall_s.push_back(v[0]);
    curve.success.push_back(v[1]);
  }
  return curve;
}

std::optional<double> time_to_success(const ValidationCurve& curve, double target) {
  for (std::size_t i = 0; i < curve.success.size(); ++i)
    if (curve.success[i] >= target) return curve.wall_s[i];
  return std::nullopt;
}

cv::Mat draw_validation_curves(const std::vector<ValidationCurve>& curves, double target) {
  std::vector<Series> series;
  double end_min = 0.0;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    Series s{curves[i].label, {}, {}, layer_color(static_cast<int>(i)), 2};
    for (std::size_t k = 0; k < curves[i].wall_s.size(); ++k) {
      s.x.push_back(curves[i].wall_s[k] / 60.0);
      s.y.push_back(100.0 * curves[i].success[k]);
    }
    if (!s.x.empty()) end_min = std::max(end_min, s.x.back());
    series.push_back(std::move(s));
  }
  char label[48];
  std::snprintf(label, sizeof label, "target %.0f %%", 100.0 * target);
  series.push_back({label, {0.0, end_min}, {100.0 * target, 100.0 * target}, {150, 150, 150}, 1});
  return plot_lines(series, {"Validation success against wall time of training", "minutes since the start", "validation success %"});
}

}  // namespace agv::viz
