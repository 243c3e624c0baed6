#pragma once
// The paper's Fig. 3 (training reward per episode with its moving average),
// and the one reader of a run's episodes.csv it is drawn from: the trainer
// draws it at each checkpoint, `agv figures --run` from a finished run.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "agv/status.hpp"

namespace agv::viz {

// episodes.csv, as the trainer's run log writes it.
inline constexpr const char* kEpisodesCsvHeader = "episode,env_steps,reward,steps,outcome";

// The reward column of an episodes.csv, in episode order.
Result<std::vector<double>> read_episode_rewards(const std::string& path);

cv::Mat draw_training_reward(const std::vector<double>& rewards);

}  // namespace agv::viz
