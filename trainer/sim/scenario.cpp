#include "sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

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

Vec2 point(const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence() || node.size() != 2) fail(node, key, "expected a point [x, y]");
  return {number(node[0], key + "[0]"), number(node[1], key + "[1]")};
}

void require_map(const YAML::Node& node, const std::string& key) {
  if (!node.IsMap()) fail(node, key, "expected a mapping");
}

Pose2 pose(const YAML::Node& node, const std::string& key) {
  require_map(node, key);
  return {number(node, "x", key + ".x"), number(node, "y", key + ".y"), number_or(node, "theta", key + ".theta", 0.0)};
}

std::vector<PathItem> path_items(const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence() || node.size() < 2) fail(node, key, "expected a list of at least two items (points [x, y] or arcs)");
  std::vector<PathItem> items;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (item.IsSequence()) {
      items.emplace_back(point(item, k));
    } else if (item.IsMap() && item["arc"]) {
      const YAML::Node arc = item["arc"];
      require_map(arc, k + ".arc");
      const double angle = number(arc, "angle_deg", k + ".arc.angle_deg");
      if (angle == 0 || std::abs(angle) > 360) fail(arc["angle_deg"], k + ".arc.angle_deg", "must be non-zero and within [-360, 360]");
      items.emplace_back(PathArc{positive(arc, "radius", k + ".arc.radius"), angle});
    } else {
      fail(item, k, "expected a point [x, y] or {arc: {radius: R, angle_deg: A}}");
    }
    if (i == 0 && !std::holds_alternative<Vec2>(items[0])) fail(item, k, "a path must start with a point");
  }
  return items;
}

Scenario parse(const YAML::Node& root) {
  if (!root.IsMap()) fail(root, "<root>", "a scenario is a mapping");
  Scenario sc;
  static const char* known[] = {"name", "aisle_width", "path", "start", "obstacles", "agvs", "seed", "goal_distance", "max_steps"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok) fail(kv.first, key, "unknown key");
  }
  if (root["name"]) sc.name = root["name"].as<std::string>();
  sc.aisle_width = positive(root, "aisle_width", "aisle_width");
  if (!root["path"]) fail(root, "path", "missing");
  sc.path = path_items(root["path"], "path");
  if (!root["start"]) fail(root, "start", "missing");
  sc.start = pose(root["start"], "start");
  if (const YAML::Node obs = root["obstacles"]) {
    if (!obs.IsSequence()) fail(obs, "obstacles", "expected a list");
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string k = "obstacles[" + std::to_string(i) + "]";
      require_map(obs[i], k);
      ObstacleSpec o;
      o.position = {number(obs[i], "x", k + ".x"), number(obs[i], "y", k + ".y")};
      o.radius = positive(obs[i], "r", k + ".r");
      o.velocity = {number_or(obs[i], "vx", k + ".vx", 0.0), number_or(obs[i], "vy", k + ".vy", 0.0)};
      sc.obstacles.push_back(o);
    }
  }
  if (const YAML::Node agvs = root["agvs"]) {
    if (!agvs.IsSequence()) fail(agvs, "agvs", "expected a list");
    for (std::size_t i = 0; i < agvs.size(); ++i) {
      const std::string k = "agvs[" + std::to_string(i) + "]";
      require_map(agvs[i], k);
      AgvSpec a;
      if (!agvs[i]["start"]) fail(agvs[i], k + ".start", "missing");
      a.start = pose(agvs[i]["start"], k + ".start");
      if (!agvs[i]["path"]) fail(agvs[i], k + ".path", "missing");
      a.path = path_items(agvs[i]["path"], k + ".path");
      if (agvs[i]["speed"]) a.speed = positive(agvs[i], "speed", k + ".speed");
      sc.agvs.push_back(std::move(a));
    }
  }
  if (const YAML::Node seed = root["seed"]) {
    const double v = number(seed, "seed");
    if (v < 0 || v != std::floor(v)) fail(seed, "seed", "must be a non-negative integer");
    sc.seed = static_cast<std::uint64_t>(v);
  }
  if (root["goal_distance"]) sc.goal_distance = positive(root, "goal_distance", "goal_distance");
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
    if (auto dense = densify_path(sc.path, 0.05); !dense.ok())
      return Status{StatusCode::invalid_argument, source + ": key 'path': " + dense.status().message()};
    return sc;
  } catch (const ParseError& e) {
    return Status{StatusCode::parse_error, source + ":" + std::to_string(e.line) + ": " + e.what()};
  } catch (const YAML::Exception& e) {
    return Status{StatusCode::parse_error, source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
}

Result<Scenario> load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status{StatusCode::io_error, "cannot open scenario file '" + path + "'"};
  std::stringstream buf;
  buf << in.rdbuf();
  return parse_scenario(buf.str(), path);
}

Result<std::vector<Vec2>> densify_path(const std::vector<PathItem>& items, double spacing) {
  if (items.empty() || !std::holds_alternative<Vec2>(items.front()))
    return Status{StatusCode::invalid_argument, "a path must start with a point"};
  std::vector<Vec2> out{std::get<Vec2>(items.front())};
  double heading = 0.0;
  bool have_heading = false;
  for (std::size_t i = 1; i < items.size(); ++i) {
    const Vec2 from = out.back();
    if (const Vec2* p = std::get_if<Vec2>(&items[i])) {
      const double len = norm(*p - from);
      if (len < 1e-9) return Status{StatusCode::invalid_argument, "item " + std::to_string(i) + " repeats the previous point"};
      const int steps = std::max(1, static_cast<int>(std::ceil(len / spacing)));
      for (int j = 1; j <= steps; ++j) out.push_back(from + (static_cast<double>(j) / steps) * (*p - from));
      heading = std::atan2(p->y - from.y, p->x - from.x);
    } else {
      const PathArc& arc = std::get<PathArc>(items[i]);
      if (!have_heading && i == 1)
        return Status{StatusCode::invalid_argument, "item 1: an arc needs a segment before it to continue from"};
      const double sweep = arc.angle_deg * M_PI / 180.0;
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
