#pragma once
// JSON forms of simulator results, shared by the commands that print them.
#include <nlohmann/json.hpp>

#include "eval/episode.hpp"

namespace agv::cli {

nlohmann::json to_json(const sim::RewardTerms& r);
// {outcome, collision?, steps, trajectory, reward}, as `agv sim --json` prints.
nlohmann::json to_json(const eval::EpisodeRecord& rec, bool with_trajectory = true);

}  // namespace agv::cli
