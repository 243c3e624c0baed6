#include "viz/training_reward.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "viz/plot_png.hpp"

namespace agv::viz {

Result<std::vector<double>> read_episode_rewards(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status{StatusCode::io_error, "cannot read '" + path + "'"};
  std::string line;
  if (!std::getline(in, line) || line != kEpisodesCsvHeader)
    return Status{StatusCode::parse_error, path + ": not an episodes.csv (header '" + std::string(kEpisodesCsvHeader) + "')"};
  std::vector<double> rewards;
  for (int row = 2; std::getline(in, line); ++row) {
    // The reward is the third column.
    const auto a = line.find(','), b = a == std::string::npos ? a : line.find(',', a + 1);
    const auto c = b == std::string::npos ? b : line.find(',', b + 1);
    if (c == std::string::npos) return Status{StatusCode::parse_error, path + ":" + std::to_string(row) + ": fewer than 4 columns"};
    const std::string cell = line.substr(b + 1, c - b - 1);
    char* end = nullptr;
    const double r = std::strtod(cell.c_str(), &end);
    if (end == cell.c_str() || *end != '\0' || !std::isfinite(r))
      return Status{StatusCode::parse_error, path + ":" + std::to_string(row) + ": reward '" + cell + "' is not a finite number"};
    rewards.push_back(r);
  }
  return rewards;
}

cv::Mat draw_training_reward(const std::vector<double>& rewards) {
  std::vector<double> x(rewards.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i + 1);
  return plot_lines({{"episode reward", x, rewards, {200, 170, 120}, 1},
                     {"moving average (100)", x, moving_average(rewards, 100), {150, 40, 20}, 2}},
                    {"Training reward per episode (the paper's Fig. 3)", "episode", "reward"});
}

}  // namespace agv::viz
