#include "sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "config/yaml_section.hpp"
#include "files/small_file.hpp"
#include "sim/map_route.hpp"

namespace agv::sim {
namespace {

// Internal to the parser: carries the line and key of the first problem.
struct ParseError : std::runtime_error {
  int line;
  ParseError(int line_, const std::string& msg) : std::runtime_error(msg), line(line_) {}
};

int line_of(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

[[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) {
  throw ParseError(line_of(at), "key '" + key + "': " + what);
}

double number(const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) fail(node, key, "expected a number");
  double v;
  if (!YAML::convert<double>::decode(node, v)) fail(node, key, "expected a number, got '" + node.Scalar() + "'");
  if (!std::isfinite(v)) fail(node, key, "must be finite");
  return v;
}

double number(const YAML::Node& map, const std::string& name, const std::string& key) {
  const YAML::Node n = map[name];
  if (!n) fail(map, key, "missing");
  return number(n, key);
}

double number_or(const YAML::Node& map, const std::string& name, const std::string& key, double fallback) {
  const YAML::Node n = map[name];
  return n ? number(n, key) : fallback;
}

double positive(const YAML::Node& map, const std::string& name, const std::string& key) {
  const double v = number(map, name, key);
  if (!(v > 0)) fail(map[name], key, "must be positive");
  return v;
}

// Within the documented limits (scenario.hpp), so that no file can make the
// simulator allocate without bound.
double bounded(double v, const YAML::Node& at, const std::string& key, double lo, double hi) {
  if (!(v >= lo && v <= hi)) fail(at, key, config::plain(v) + " is outside [" + config::plain(lo) + ", " + config::plain(hi) + "]");
  return v;
}
double coordinate(const YAML::Node& map, const std::string& name, const std::string& key) {
  return bounded(number(map, name, key), map[name], key, -kMaxCoordinate, kMaxCoordinate);
}

Vec2 point(const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence() || node.size() != 2) fail(node, key, "expected a point [x, y]");
  return {bounded(number(node[0], key + "[0]"), node[0], key + "[0]", -kMaxCoordinate, kMaxCoordinate),
          bounded(number(node[1], key + "[1]"), node[1], key + "[1]", -kMaxCoordinate, kMaxCoordinate)};
}

// A mapping whose keys are all in `known`, none twice.
void require_map(const YAML::Node& node, const std::string& key, const std::vector<const char*>& known) {
  if (!node.IsMap()) fail(node, key, "expected a mapping");
  if (auto p = config::key_problem(node, known)) fail(p->at, key + "." + p->key, p->what);
}


// vx/vy (constant velocity) or path + speed (waypoints), and when it starts.
ObstacleMotion motion(const YAML::Node& o, const std::string& k) {
  ObstacleMotion m;
  const bool velocity = o["vx"] || o["vy"];
  if (velocity && o["path"]) fail(o["path"], k + ".path", "give vx/vy or path, not both");
  for (const char* v : {"vx", "vy"})
    if (o[v]) bounded(number(o[v], k + "." + v), o[v], k + "." + v, -kMaxSpeed, kMaxSpeed);
  m.velocity = {number_or(o, "vx", k + ".vx", 0.0), number_or(o, "vy", k + ".vy", 0.0)};
  if (const YAML::Node p = o["path"]) {
    if (!p.IsSequence() || p.size() < 1 || p.size() > kMaxPathItems)
      fail(p, k + ".path", "expected a list of 1 to " + std::to_string(kMaxPathItems) + " waypoints [x, y]");
    for (std::size_t j = 0; j < p.size(); ++j) m.waypoints.push_back(point(p[j], k + ".path[" + std::to_string(j) + "]"));
    if (!o["speed"]) fail(o, k + ".speed", "missing (a path needs a speed)");
    m.speed = bounded(positive(o, "speed", k + ".speed"), o["speed"], k + ".speed", 0.0, kMaxSpeed);
  } else if (o["speed"] || o["loop"]) {
    fail(o["speed"] ? o["speed"] : o["loop"], k + (o["speed"] ? ".speed" : ".loop"), "goes with a path");
  }
  if (o["start_time"]) m.start_time = bounded(number(o["start_time"], k + ".start_time"), o["start_time"], k + ".start_time", 0.0, kMaxStartTime);
  if (const YAML::Node y = o["yields"]) {
    if (!y.IsScalar() || !YAML::convert<bool>::decode(y, m.yields)) fail(y, k + ".yields", "expected true or false");
  }
  if (const YAML::Node l = o["loop"]) {
    if (!l.IsScalar() || !YAML::convert<bool>::decode(l, m.loop)) fail(l, k + ".loop", "expected true or false");
  }
  return m;
}

Pose2 pose(const YAML::Node& node, const std::string& key) {
  require_map(node, key, {"x", "y", "theta"});
  const double theta = number_or(node, "theta", key + ".theta", 0.0);
  if (node["theta"]) bounded(theta, node["theta"], key + ".theta", -4 * M_PI, 4 * M_PI);
  return {coordinate(node, "x", key + ".x"), coordinate(node, "y", key + ".y"), theta};
}

std::vector<PathItem> path_items(const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence() || node.size() < 2) fail(node, key, "expected a list of at least two items (points [x, y] or arcs)");
  if (node.size() > kMaxPathItems) fail(node, key, std::to_string(node.size()) + " items exceed the limit of " + std::to_string(kMaxPathItems));
  std::vector<PathItem> items;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (item.IsSequence()) {
      items.emplace_back(point(item, k));
    } else if (item.IsMap() && item["arc"]) {
      require_map(item, k, {"arc"});
      const YAML::Node arc = item["arc"];
      require_map(arc, k + ".arc", {"radius", "angle_deg"});
      const double angle = number(arc, "angle_deg", k + ".arc.angle_deg");
      if (angle == 0 || std::abs(angle) > 360) fail(arc["angle_deg"], k + ".arc.angle_deg", "must be non-zero and within [-360, 360]");
      items.emplace_back(PathArc{bounded(positive(arc, "radius", k + ".arc.radius"), arc["radius"], k + ".arc.radius", 0.0, kMaxCoordinate), angle});
    } else {
      fail(item, k, "expected a point [x, y] or {arc: {radius: R, angle_deg: A}}");
    }
    if (i == 0 && !std::holds_alternative<Vec2>(items[0])) fail(item, k, "a path must start with a point");
  }
  return items;
}

Scenario parse(const YAML::Node& root) {
  if (!root.IsMap()) fail(root, "<root>", "a scenario is a mapping");
  if (auto p = config::key_problem(root, {"name", "aisle_width", "path", "start", "obstacles", "agvs", "seed", "goal_distance", "max_steps",
                                          "map", "from", "to"}))
    fail(p->at, p->key, p->what);
  Scenario sc;
  if (root["name"]) {
    if (!root["name"].IsScalar()) fail(root["name"], "name", "expected a text");
    sc.name = root["name"].Scalar();
  }
  if (const YAML::Node m = root["map"]) {
    if (!m.IsScalar() || m.Scalar().empty()) fail(m, "map", "expected a map_server YAML file name");
    sc.map_file = m.Scalar();
  }
  // On a map, a route may be planned instead of given: `from` and `to`.
  const bool planned = root["from"] || root["to"];
  if (planned) {
    if (sc.map_file.empty()) fail(root["from"] ? root["from"] : root["to"], root["from"] ? "from" : "to", "needs a map: to plan the route on");
    if (root["path"] || root["start"]) fail(root["path"] ? root["path"] : root["start"], root["path"] ? "path" : "start", "goes with a given route, not with from/to");
    if (!root["from"] || !root["to"]) fail(root, root["from"] ? "to" : "from", "missing (from and to go together)");
    sc.from = point(root["from"], "from");
    sc.to = point(root["to"], "to");
    sc.goal_distance = 0.0;
  }
  if (root["aisle_width"] || !planned)
    sc.aisle_width = bounded(positive(root, "aisle_width", "aisle_width"), root["aisle_width"], "aisle_width", 0.0, kMaxAisleWidth);
  else
    sc.aisle_width = 0.0;  // from the map's free space along the route
  if (!planned) {
    if (!root["path"]) fail(root, "path", "missing");
    sc.path = path_items(root["path"], "path");
    if (!root["start"]) fail(root, "start", "missing");
    sc.start = pose(root["start"], "start");
  }
  if (const YAML::Node obs = root["obstacles"]) {
    if (!obs.IsSequence()) fail(obs, "obstacles", "expected a list");
    if (obs.size() > kMaxObstacles) fail(obs, "obstacles", std::to_string(obs.size()) + " exceed the limit of " + std::to_string(kMaxObstacles));
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string k = "obstacles[" + std::to_string(i) + "]";
      require_map(obs[i], k, {"x", "y", "r", "vx", "vy", "path", "speed", "start_time", "loop", "yields"});
      ObstacleSpec o;
      o.position = {coordinate(obs[i], "x", k + ".x"), coordinate(obs[i], "y", k + ".y")};
      o.radius = bounded(positive(obs[i], "r", k + ".r"), obs[i]["r"], k + ".r", 0.0, kMaxObstacleRadius);
      o.motion = motion(obs[i], k);
      sc.obstacles.push_back(o);
    }
  }
  if (const YAML::Node agvs = root["agvs"]) {
    if (!agvs.IsSequence()) fail(agvs, "agvs", "expected a list");
    if (agvs.size() > kMaxAgvs) fail(agvs, "agvs", std::to_string(agvs.size()) + " exceed the limit of " + std::to_string(kMaxAgvs));
    for (std::size_t i = 0; i < agvs.size(); ++i) {
      const std::string k = "agvs[" + std::to_string(i) + "]";
      require_map(agvs[i], k, {"start", "path", "speed", "planner", "model"});
      AgvSpec a;
      if (!agvs[i]["start"]) fail(agvs[i], k + ".start", "missing");
      a.start = pose(agvs[i]["start"], k + ".start");
      if (!agvs[i]["path"]) fail(agvs[i], k + ".path", "missing");
      a.path = path_items(agvs[i]["path"], k + ".path");
      if (agvs[i]["speed"]) a.speed = bounded(positive(agvs[i], "speed", k + ".speed"), agvs[i]["speed"], k + ".speed", 0.0, kMaxSpeed);
      if (const YAML::Node p = agvs[i]["planner"]) {
        a.planner = p.IsScalar() ? p.Scalar() : "";
        if (a.planner != "blind" && a.planner != "tentacle-rule" && a.planner != "drl" && a.planner != "self")
          fail(p, k + ".planner", "expected blind | tentacle-rule | drl | self");
      }
      if (const YAML::Node m = agvs[i]["model"]) {
        if (!m.IsScalar() || m.Scalar().empty()) fail(m, k + ".model", "expected an ONNX file name");
        if (a.planner != "drl") fail(m, k + ".model", "goes with planner: drl");
        a.model = m.Scalar();
      }
      sc.agvs.push_back(std::move(a));
    }
  }
  if (const YAML::Node seed = root["seed"]) {
    const std::string text = seed.IsScalar() ? seed.Scalar() : "";
    const auto value = config::parse_seed(text);
    if (!value) fail(seed, "seed", "'" + text + "' is not " + config::kSeedRange);
    sc.seed = *value;
  }
  if (root["goal_distance"])
    sc.goal_distance = bounded(positive(root, "goal_distance", "goal_distance"), root["goal_distance"], "goal_distance", 0.0, kMaxPathLength);
  if (const YAML::Node m = root["max_steps"]) {
    const double v = number(m, "max_steps");
    if (v < 1 || v > 1e7 || v != std::floor(v)) fail(m, "max_steps", "must be an integer in [1, 1e7]");
    sc.max_steps = static_cast<int>(v);
  }
  return sc;
}

}  // namespace

Result<Scenario> parse_scenario(const std::string& yaml_text, const std::string& source) {
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    Scenario sc = parse(root);
    if (sc.from) return sc;  // the route comes from the map, in load_scenario
    auto dense = densify_path(sc.path, 0.05);
    if (!dense.ok()) return Status{dense.status().code(), source + ": key 'path': " + dense.status().message()};
    if (auto at = first_crossing(*dense))
      return Status{StatusCode::invalid_argument, source + ": key 'path': crosses itself near (" + config::plain(at->x) + ", " +
                                                      config::plain(at->y) + ")"};
    for (std::size_t i = 0; i < sc.agvs.size(); ++i) {
      auto other = densify_path(sc.agvs[i].path, 0.05);
      const std::string key = source + ": key 'agvs[" + std::to_string(i) + "].path': ";
      if (!other.ok()) return Status{other.status().code(), key + other.status().message()};
      if (first_crossing(*other)) return Status{StatusCode::invalid_argument, key + "crosses itself"};
    }
    return sc;
  } catch (const ParseError& e) {
    return Status{StatusCode::parse_error, source + ":" + std::to_string(e.line) + ": " + e.what()};
  } catch (const YAML::Exception& e) {
    return Status{StatusCode::parse_error, source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
}

Result<Scenario> load_scenario(const std::string& path) {
  auto text = files::read_small_file(path, kMaxScenarioBytes);
  if (!text.ok()) return Status{text.status().code(), "scenario: " + text.status().message()};
  auto sc = parse_scenario(*text, path);
  if (sc.ok() && sc->name == Scenario{}.name) sc->name = path;  // what later messages about the scene call it
  if (!sc.ok() || sc->map_file.empty()) return sc;
  namespace fs = std::filesystem;
  const fs::path map_path = fs::path(sc->map_file).is_absolute() ? fs::path(sc->map_file) : fs::path(path).parent_path() / sc->map_file;
  auto world = maps::MapWorld::load(map_path.string());
  if (!world.ok()) return Status{world.status().code(), path + ": key 'map': " + world.status().message()};
  if (!sc->from) {
    sc->map = *world;
    return sc;
  }
  auto routed = map_route_scenario(*world, *sc->from, *sc->to);
  if (!routed.ok()) return Status{routed.status().code(), path + ": key 'from': " + routed.status().message()};
  // The file's own parts on the planned route.
  routed->name = sc->name;
  routed->obstacles = std::move(sc->obstacles);
  routed->agvs = std::move(sc->agvs);
  routed->seed = sc->seed;
  routed->max_steps = sc->max_steps;
  routed->from = sc->from, routed->to = sc->to;
  if (sc->aisle_width > 0.0) routed->aisle_width = sc->aisle_width;
  return routed;
}

std::optional<Vec2> first_crossing(const std::vector<Vec2>& pts) {
  // Segments binned in 1 m cells; only segments sharing a cell are tested.
  auto cell = [](double v) { return static_cast<std::int64_t>(std::floor(v)); };
  auto key = [](std::int64_t cx, std::int64_t cy) { return (cx << 32) ^ (cy & 0xffffffff); };
  auto cross = [](Vec2 o, Vec2 a, Vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 a = pts[i], b = pts[i + 1];
    for (std::int64_t cx = cell(std::min(a.x, b.x)); cx <= cell(std::max(a.x, b.x)); ++cx)
      for (std::int64_t cy = cell(std::min(a.y, b.y)); cy <= cell(std::max(a.y, b.y)); ++cy) {
        std::vector<std::size_t>& here = grid[key(cx, cy)];
        for (std::size_t j : here) {
          if (j + 1 >= i) continue;  // neighbours share an end point
          const Vec2 c = pts[j], d = pts[j + 1];
          // Touching counts: a path that meets itself at a shared point crosses too.
          const double d1 = cross(a, b, c), d2 = cross(a, b, d), d3 = cross(c, d, a), d4 = cross(c, d, b);
          const bool boxes = std::max(std::min(a.x, b.x), std::min(c.x, d.x)) <= std::min(std::max(a.x, b.x), std::max(c.x, d.x)) &&
                             std::max(std::min(a.y, b.y), std::min(c.y, d.y)) <= std::min(std::max(a.y, b.y), std::max(c.y, d.y));
          if (boxes && d1 * d2 <= 0 && d3 * d4 <= 0) return a;
        }
        here.push_back(i);
      }
  }
  return std::nullopt;
}

Result<std::vector<Vec2>> densify_path(const std::vector<PathItem>& items, double spacing) {
  if (items.empty() || !std::holds_alternative<Vec2>(items.front()))
    return Status{StatusCode::invalid_argument, "a path must start with a point"};
  std::vector<Vec2> out{std::get<Vec2>(items.front())};
  double heading = 0.0, total = 0.0;
  bool have_heading = false;
  // Checked before each item is densified: no path can allocate without bound.
  auto too_long = [&](double len) { return (total += len) > kMaxPathLength; };
  const Status long_path{StatusCode::out_of_range, "longer than the limit of " + config::plain(kMaxPathLength) + " m"};
  for (std::size_t i = 1; i < items.size(); ++i) {
    const Vec2 from = out.back();
    if (const Vec2* p = std::get_if<Vec2>(&items[i])) {
      const double len = norm(*p - from);
      if (len < 1e-9) return Status{StatusCode::invalid_argument, "item " + std::to_string(i) + " repeats the previous point"};
      if (too_long(len)) return long_path;
      const int steps = std::max(1, static_cast<int>(std::ceil(len / spacing)));
      for (int j = 1; j <= steps; ++j) out.push_back(from + (static_cast<double>(j) / steps) * (*p - from));
      heading = std::atan2(p->y - from.y, p->x - from.x);
    } else {
      const PathArc& arc = std::get<PathArc>(items[i]);
      if (!have_heading && i == 1)
        return Status{StatusCode::invalid_argument, "item 1: an arc needs a segment before it to continue from"};
      const double sweep = arc.angle_deg * M_PI / 180.0;
      if (too_long(std::abs(sweep) * arc.radius)) return long_path;
      const double side = sweep > 0 ? 1.0 : -1.0;  // left turn: centre on the left
      const Vec2 center = from + (side * arc.radius) * Vec2{-std::sin(heading), std::cos(heading)};
      const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(sweep) * arc.radius / spacing)));
      const double start_angle = heading - side * M_PI / 2.0;  // centre -> from
      for (int j = 1; j <= steps; ++j) {
        const double a = start_angle + sweep * j / steps;
        out.push_back(center + arc.radius * Vec2{std::cos(a), std::sin(a)});
      }
      heading += sweep;
    }
    have_heading = true;
  }
  return out;
}

}  // namespace agv::sim
