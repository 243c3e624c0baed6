#include "eval/suites.hpp"

#include <cmath>
#include <filesystem>

#include "agv/global_path.hpp"
#include "eval/evaluation.hpp"
#include "files/data_dir.hpp"
#include "sim/rng.hpp"

namespace agv::eval {
namespace {

// One obstacle that leaves `gap` metres between itself and the far wall,
// placed 3 m ahead in a straight aisle: the AGV must squeeze by.
sim::Scenario narrow(std::uint64_t seed) {
  sim::Rng rng((std::uint64_t{1} << 40) + 7777 * seed + 1);
  sim::Scenario sc;
  sc.name = "narrow-" + std::to_string(seed);
  sc.seed = seed;
  sc.path = {Vec2{0, 0}, Vec2{10, 0}};
  sc.start = {0, rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.1)};
  const double gap = rng.uniform(0.50, 0.60), r = 0.5, side = rng.bernoulli(0.5) ? 1.0 : -1.0;
  // Gap between the obstacle's far side and the opposite wall at y = -side * 1.
  const double centre = side * (r - 1.0 + gap);  // |c| = gap - 0.5: the obstacle covers the rest
  sc.obstacles = {{{rng.uniform(2.5, 3.5), centre}, r, {}}};
  sc.goal_distance = 5.0;
  return sc;
}

}  // namespace

Result<std::vector<sim::Scenario>> map_suite(const std::string& map_yaml, int count, std::uint64_t seed) {
  auto world = maps::MapWorld::load(map_yaml);
  if (!world.ok()) return world.status();
  std::vector<sim::Scenario> out;
  for (int i = 0; i < count; ++i) {
    auto sc = sim::random_map_scenario(*world, {}, (std::uint64_t{1} << 40) + seed * 100003ULL + static_cast<std::uint64_t>(i));
    if (!sc.ok()) return sc.status();
    out.push_back(std::move(sc).value());
  }
  return out;
}

std::vector<std::string> suite_names() {
  return {"paper-straight", "paper-turn", "random-static", "random-dynamic", "random-dynamic-blind", "multi-agv", "crossing", "narrow-passage"};
}

Result<std::vector<sim::Scenario>> make_suite(const std::string& name, int count, std::uint64_t seed) {
  if (name == "paper-straight" || name == "paper-turn") {
    auto sc = sim::load_scenario(files::data_path("scenarios/" + name + ".yaml"));
    if (!sc.ok()) return sc.status();
    return std::vector<sim::Scenario>{*sc};
  }
  sim::RandomScenarioConfig rc;
  if (name == "random-static") return evaluation_scenarios(rc, count, seed);
  if (name == "random-dynamic") {  // half the obstacles moving, an oncoming AGV that sees and reacts, people crossing
    rc.moving_probability = 0.5;
    rc.other_agvs = 1;
    rc.other_agv_planners = {"tentacle-rule", "drl"};
    rc.crossing_probability = 0.5;
    return evaluation_scenarios(rc, count, seed);
  }
  if (name == "random-dynamic-blind") {  // the first random-dynamic: the oncoming AGV drives blind
    rc.moving_probability = 0.5;
    rc.other_agvs = 1;
    return evaluation_scenarios(rc, count, seed);
  }
  if (name == "multi-agv") {  // 2-4 AGVs sharing the aisle both ways, every one driven by the planner under test
    rc.obstacles_min = 0, rc.obstacles_max = 2;
    rc.other_agv_planners = {"self"};
    rc.same_way_probability = 0.5;
    rc.other_agv_speed = 0.5;
    std::vector<sim::Scenario> out;
    for (int i = 0; i < count; ++i) {
      rc.other_agvs = 1 + i % 3;
      auto one = evaluation_scenarios(rc, 1, seed * 100003ULL + static_cast<std::uint64_t>(i) + (std::uint64_t{1} << 20));
      out.push_back(std::move(one.front()));
    }
    return out;
  }
  if (name == "crossing") {  // random-static with a person crossing ahead in every scene
    rc.crossing_probability = 1.0;
    return evaluation_scenarios(rc, count, seed);
  }
  if (name == "narrow-passage") {
    std::vector<sim::Scenario> out;
    for (int i = 0; i < count; ++i) out.push_back(narrow(seed * 100003ULL + static_cast<std::uint64_t>(i)));
    return out;
  }
  if (name.rfind("density-", 0) == 0) {
    const int n = std::atoi(name.c_str() + 8);
    if (n < 0 || n > 8) return Status{StatusCode::invalid_argument, "density-N takes N in 0..8"};
    rc.curve_probability = 0.0;
    rc.obstacles_min = rc.obstacles_max = n;
    rc.aisle_length = 12.0;
    rc.goal_distance = 7.0;
    return evaluation_scenarios(rc, count, seed);
  }
  if (std::filesystem::exists(name)) {
    auto sc = sim::load_scenario(name);
    if (!sc.ok()) return sc.status();
    return std::vector<sim::Scenario>{*sc};
  }
  return Status{StatusCode::invalid_argument, "unknown suite '" + name + "' (paper-straight, paper-turn, random-static, "
                                                                         "random-dynamic, random-dynamic-blind, multi-agv, crossing, narrow-passage, "
                                                                         "density-N, or a file)"};
}

const std::vector<std::string>& validation_suite_names() {
  static const std::vector<std::string> names{"random-static", "random-dynamic", "multi-agv", "crossing", "narrow-passage"};
  return names;
}

std::vector<sim::Scenario> validation_mix(int episodes, const std::vector<std::string>& chosen) {
  const std::vector<std::string>& suites = chosen.empty() ? validation_suite_names() : chosen;
  std::vector<sim::Scenario> out;
  for (std::size_t i = 0; i < suites.size(); ++i) {
    const int share = episodes / static_cast<int>(suites.size()) + (static_cast<int>(i) < episodes % static_cast<int>(suites.size()));
    if (share == 0) continue;
    auto part = make_suite(suites[i], share, 0);  // the random suites cannot fail
    for (sim::Scenario& sc : *part) out.push_back(std::move(sc));
  }
  return out;
}

}  // namespace agv::eval
