#pragma once
// Validation success against wall time of training runs (each run's
// metrics.csv), and when each first reached a target: how long training
// takes to reach a quality, the figure beside the paper's Fig. 3.
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "agv/status.hpp"

namespace agv::viz {

struct ValidationCurve {
  std::string label;
  std::vector<double> wall_s, success;  // per metrics row: seconds since the start, the last export's validation success
};

// The wall_s and eval_success columns of a run's metrics.csv (found by name).
Result<ValidationCurve> read_validation_curve(const std::string& metrics_csv, const std::string& label);

// The first wall time at which the validation success reached `target`.
std::optional<double> time_to_success(const ValidationCurve& curve, double target);

// Success in percent against minutes, one line per run, the target dashed.
cv::Mat draw_validation_curves(const std::vector<ValidationCurve>& curves, double target);

}  // namespace agv::viz
