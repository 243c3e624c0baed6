#pragma once
// The benchmark suites `agv eval --suite` runs, each a seeded set of
// scenarios whose seeds training never draws:
//   paper-straight, paper-turn   the paper's section-4 scenarios (1 each)
//   random-static                Table-2 aisles, 1-3 static obstacles
//   random-dynamic               as above, half the obstacles moving (<= 0.2 m/s), an oncoming AGV that
//                                sees and reacts (tentacle rule or the shipped actor, with its safety
//                                stop), and in half the scenes a person crossing
//   random-dynamic-blind         half the obstacles moving and an oncoming AGV that drives blind
//   multi-agv                    2-4 AGVs sharing the aisle in both directions, every one driven by
//                                the planner under evaluation (self-play)
//   crossing                     random-static with a person crossing the aisle ahead (0.8-1.3 m/s)
//   narrow-passage               one obstacle leaving a gap of 0.50-0.60 m beside it for the 0.4 m AGV
//   density-N                    straight aisles with exactly N obstacles (for the density figure)
// A FILE argument is one scenario file.
#include <string>
#include <vector>

#include "sim/map_route.hpp"
#include "sim/random_scenario.hpp"

namespace agv::eval {

std::vector<std::string> suite_names();
// `count` applies to the random suites (default 500).
Result<std::vector<sim::Scenario>> make_suite(const std::string& name_or_file, int count, std::uint64_t seed);

// `count` random start/goal pairs on a map (sim/map_route.hpp: a route, 0-2
// obstacles on it, a person crossing in half the scenes), seeds derived from
// `seed` as the random suites' are.
Result<std::vector<sim::Scenario>> map_suite(const std::string& map_yaml, int count, std::uint64_t seed);

// The trainer's validation set: `episodes` scenes of seed set 0 (never
// trained on, never reported), split evenly over the random suites
// (random-static, random-dynamic, multi-agv, crossing, narrow-passage), so an export is
// selected for every kind of scene, not for the training distribution alone.
// Crossing scenes need a wait and a restart; a timeout counts as a failure.
// `suites` narrows the split to some of them (TrainConfig::validation_suites;
// empty: all five).
std::vector<sim::Scenario> validation_mix(int episodes, const std::vector<std::string>& suites = {});
const std::vector<std::string>& validation_suite_names();  // the five

}  // namespace agv::eval
