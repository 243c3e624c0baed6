#pragma once
// Resolving a --scenario argument: a file path, the name of a shipped
// scenario (e.g. "paper-straight" or "paper-straight.yaml"), or "random"
// (drawn from the seed).
#include <cstdint>
#include <string>

#include "sim/scenario.hpp"

namespace agv::cli {

// The folder of shipped scenarios (files::data_path("scenarios"), or AGV_SCENARIO_DIR).
std::string scenario_dir();
Result<sim::Scenario> resolve_scenario(const std::string& arg, std::uint64_t seed);

}  // namespace agv::cli
