#pragma once
// A scenario: the aisle, the global path, the AGV's start, the obstacles and
// the other AGVs of one episode. Loaded from YAML (see trainer/scenarios/ for
// the format, documented in README.md) or drawn by random_scenario.hpp.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "agv/status.hpp"
#include "agv/vec2.hpp"
#include "maps/map_world.hpp"
#include "sim/obstacle_motion.hpp"

namespace agv::sim {

// A path is a list of points and arcs. An arc continues from the heading of
// the segment (or arc) before it: positive angle = left turn.
struct PathArc {
  double radius = 1.0;     // [m], > 0
  double angle_deg = 90.0; // signed
};
using PathItem = std::variant<Vec2, PathArc>;

struct ObstacleSpec {
  Vec2 position;  // where it is at the start
  double radius = 0.5;
  ObstacleMotion motion;  // none: a static obstacle
};

// Another AGV in the aisle, driving its own path. `planner`: "blind" (pure
// pursuit, sees nothing: the default, today's meaning of every file),
// "tentacle-rule", "drl" (`model`, default the shipped actor) or "self" (the
// planner being evaluated, as the paper trains: every AGV a dynamic obstacle
// to the others); all but blind see with their own laser, have a safety stop
// (sim/agent_driver.hpp) and park at their path end.
struct AgvSpec {
  Pose2 start;
  std::vector<PathItem> path;
  double speed = 0.5;
  std::string planner = "blind";
  std::string model;
};

// Limits a scenario file must keep (refused at parse time, naming the key):
// nothing in a file can make the simulator allocate without bound.
inline constexpr double kMaxCoordinate = 10000.0;     // |x|, |y| [m], and arc radii
inline constexpr double kMaxPathLength = 5000.0;      // the global path and goal_distance [m]
inline constexpr double kMaxAisleWidth = 50.0;        // [m]
inline constexpr double kMaxObstacleRadius = 50.0;    // [m]
inline constexpr double kMaxSpeed = 10.0;             // obstacles and other AGVs [m/s]
inline constexpr std::size_t kMaxObstacles = 1000;
inline constexpr std::size_t kMaxAgvs = 16;
inline constexpr std::size_t kMaxPathItems = 10000;   // also waypoints of one obstacle
inline constexpr double kMaxStartTime = 100000.0;     // an obstacle's start_time [s]
inline constexpr std::uintmax_t kMaxScenarioBytes = 4u << 20;

struct Scenario {
  std::string name = "unnamed";
  double aisle_width = 2.0;
  std::vector<PathItem> path;
  Pose2 start;
  std::vector<ObstacleSpec> obstacles;
  std::vector<AgvSpec> agvs;
  std::uint64_t seed = 0;
  // The local target p_target lies this far along the path ahead of the
  // start's projection (Table 2: 5 m ahead of where avoidance starts);
  // 0: the path's end (routes on maps).
  double goal_distance = 5.0;
  int max_steps = 0;  // 0: derived from the goal distance (see EnvConfig)
  // On a map (Nav2 map_server YAML): its walls are what the laser sees and
  // what the AGV can hit, and the aisle is a lane around the path, not walls.
  // A file names it as `map:` (relative to the file) and gives either `path`
  // and `start`, or `from` and `to` (the route is planned: sim/map_route.hpp).
  std::string map_file;
  std::shared_ptr<const maps::MapWorld> map;
  std::optional<Vec2> from, to;
};

// Parses YAML text; `source` names the file in error messages. Errors are
// one line: "FILE:LINE: key 'path[2].arc.radius': must be positive".
// Reads no other file: a `map:` stays a name (map_file) until load_scenario.
Result<Scenario> parse_scenario(const std::string& yaml_text, const std::string& source = "<string>");
// Parses a file and loads its map (planning the route from `from` to `to`).
Result<Scenario> load_scenario(const std::string& path);

// Dense polyline of a path (spacing <= `spacing` metres along lines and arcs);
// refused beyond kMaxPathLength.
Result<std::vector<Vec2>> densify_path(const std::vector<PathItem>& items, double spacing);
// Where a polyline crosses itself (non-neighbouring segments), if it does.
std::optional<Vec2> first_crossing(const std::vector<Vec2>& points);

}  // namespace agv::sim
