#include "sim/map_route.hpp"

#include <algorithm>
#include <cmath>

#include "agv/global_path.hpp"
#include "config/yaml_section.hpp"
#include "sim/path_smoother.hpp"
#include "sim/rng.hpp"

namespace agv::sim {
namespace {

constexpr double kSpacing = 0.05;  // [m] densified route

double min_clearance(const maps::MapWorld& world, std::span<const Vec2> points) {
  double c = std::numeric_limits<double>::infinity();
  for (Vec2 p : points) c = std::min(c, world.clearance(p));
  return c;
}

// The grid route, smoothed as much as the walls allow.
Result<std::vector<Vec2>> smooth_route(const maps::MapWorld& world, const std::vector<Vec2>& grid_route, const MapRouteConfig& cfg) {
  auto dense = densify_path(std::vector<PathItem>(grid_route.begin(), grid_route.end()), kSpacing);
  if (!dense.ok()) return dense.status();
  for (double length = cfg.smoothing; length >= 0.1; length *= 0.5) {
    auto smooth = smooth_path(*dense, {.length = length});
    if (!smooth.ok()) return smooth.status();
    if (min_clearance(world, *smooth) >= cfg.min_clearance) return simplify_polyline(*smooth, 0.01);
  }
  return simplify_polyline(*dense, 0.01);  // the grid route keeps the planner's clearance itself
}

// Twice the 10th-percentile clearance along the route, within the limits.
double lane_width(const maps::MapWorld& world, std::span<const Vec2> dense, const MapRouteConfig& cfg) {
  std::vector<double> c;
  for (Vec2 p : dense) c.push_back(2.0 * world.clearance(p));
  const auto k = c.begin() + static_cast<std::ptrdiff_t>(c.size() / 10);
  std::nth_element(c.begin(), k, c.end());
  return std::clamp(*k, cfg.min_aisle_width, cfg.max_aisle_width);
}

// Free distance from `p` along unit `dir` before a wall (or `limit`).
double free_run(const maps::MapWorld& world, Vec2 p, Vec2 dir, double limit) {
  const double step = 0.5 * world.map().resolution();
  for (double d = 0.0; d < limit; d += step)
    if (world.clearance(p + d * dir) < world.map().resolution()) return d;
  return limit;
}

}  // namespace

Result<Scenario> map_route_scenario(std::shared_ptr<const maps::MapWorld> world, Vec2 from, Vec2 to, const MapRouteConfig& cfg) {
  if (!world) return Status{StatusCode::invalid_argument, "map route: no map"};
  auto grid_route = maps::plan_grid_path(*world, from, to, cfg.planner);
  if (!grid_route.ok()) return grid_route.status();
  auto route = smooth_route(*world, *grid_route, cfg);
  if (!route.ok()) return route.status();
  auto dense = densify_path(std::vector<PathItem>(route->begin(), route->end()), kSpacing);
  if (!dense.ok()) return dense.status();

  Scenario sc;
  sc.name = "map " + world->map().source() + " " + maps::point_text(from) + " -> " + maps::point_text(to);
  sc.map = world;
  sc.map_file = world->map().source();
  sc.aisle_width = lane_width(*world, *dense, cfg);
  sc.path.assign(route->begin(), route->end());
  const Vec2 t = (*dense)[1] - (*dense)[0];
  sc.start = {from.x, from.y, std::atan2(t.y, t.x)};
  sc.goal_distance = 0.0;  // the route's end
  return sc;
}

Status RandomMapConfig::validate() const {
  if (Status s = route.planner.validate(); !s.ok()) return s;
  if (!(min_distance > 1.0 && max_distance >= min_distance) || obstacles_min < 0 || obstacles_max < obstacles_min ||
      obstacles_max > 20 || !(obstacle_radius > 0.0) || !(min_gap >= 0.0) || !(crossing_probability >= 0.0 && crossing_probability <= 1.0))
    return {StatusCode::invalid_argument,
            "random map scenes: need 1 < min_distance <= max_distance, 0 <= obstacles_min <= obstacles_max <= 20, obstacle_radius > 0, "
            "min_gap >= 0, crossing_probability in [0, 1]"};
  return {};
}

Result<Scenario> random_map_scenario(std::shared_ptr<const maps::MapWorld> world, const RandomMapConfig& cfg, std::uint64_t seed) {
  if (!world) return Status{StatusCode::invalid_argument, "random map scene: no map"};
  if (Status s = cfg.validate(); !s.ok()) return s;
  const maps::OccupancyMap& map = world->map();
  // Where a start or a goal may be: free cells with room around them.
  std::vector<maps::CellIndex> spots;
  const double room = cfg.route.planner.robot_radius + 0.1;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      if (world->clearance_at(x, y) >= room) spots.push_back({x, y});
  if (spots.size() < 2) return Status{StatusCode::invalid_argument, map.source() + ": no free space with " + config::plain(room) + " m of room"};

  Rng rng(seed ^ 0x3a9b0c1d2e3f4051ULL);
  auto spot = [&] {
    const maps::CellIndex c = spots[static_cast<std::size_t>(rng.uniform() * static_cast<double>(spots.size())) % spots.size()];
    return map.centre_of(c.x, c.y);
  };
  std::optional<Scenario> found;
  for (int tries = 0; tries < 100 && !found; ++tries) {
    const Vec2 from = spot(), to = spot();
    const double d = norm(to - from);
    if (d < cfg.min_distance || d > cfg.max_distance) continue;
    auto sc = map_route_scenario(world, from, to, cfg.route);
    if (sc.ok()) found = std::move(sc).value();
  }
  if (!found) return Status{StatusCode::invalid_argument, map.source() + ": found no start and goal " + config::plain(cfg.min_distance) +
                                                              "-" + config::plain(cfg.max_distance) + " m apart with a route between them"};
  Scenario sc = std::move(*found);
  sc.name = "map-" + std::to_string(seed);
  sc.seed = seed;

  auto dense = densify_path(sc.path, kSpacing);
  if (!dense.ok()) return dense.status();
  auto path = GlobalPath::create(*dense, sc.aisle_width);
  if (!path.ok()) return path.status();
  const GlobalPath& gp = *path;
  const double half = 0.5 * sc.aisle_width;

  // Obstacles on the route, away from its ends, each leaving min_gap free on
  // one side at least (to the nearer of the wall and the lane's edge).
  std::vector<double> placed;
  const int count = rng.integer(cfg.obstacles_min, cfg.obstacles_max);
  for (int tries = 0; static_cast<int>(placed.size()) < count && tries < 100 && gp.length() > 6.0; ++tries) {
    const double s = rng.uniform(3.0, gp.length() - 3.0);
    const double lateral = rng.uniform(-0.4, 0.4) * half;
    const Vec2 n = left_normal(gp.tangent_at(s)), c = gp.point_at(s) + lateral * n;
    const double r = cfg.obstacle_radius;
    if (world->clearance(c) < r + 0.05) continue;
    const double left = free_run(*world, c, n, half - lateral + r) - r, right = free_run(*world, c, -1.0 * n, half + lateral + r) - r;
    if (std::max(left, right) < cfg.min_gap) continue;
    if (std::any_of(placed.begin(), placed.end(), [&](double p) { return std::abs(p - s) < 2.5; })) continue;
    placed.push_back(s);
    sc.obstacles.push_back({c, r, {}});
  }
  // A person crossing the route from one side to the other, timed to meet
  // the AGV (which reaches arc length s after about s / 0.5 seconds).
  if (rng.bernoulli(cfg.crossing_probability) && gp.length() > 6.0) {
    const double s = rng.uniform(3.0, gp.length() - 3.0);
    const Vec2 c = gp.point_at(s), n = left_normal(gp.tangent_at(s));
    const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
    // From beside the lane to beside it on the other side, never waiting or
    // stopping inside it: where walls leave no room there, nobody crosses.
    const double offset = half + 0.4, room = offset + 0.35;
    if (free_run(*world, c, side * n, room) >= room && free_run(*world, c, -side * n, room) >= room) {
      ObstacleSpec person;
      person.radius = 0.3;
      person.position = c + (side * offset) * n;
      person.motion.waypoints = {c - (side * offset) * n};
      person.motion.speed = rng.uniform(0.8, 1.3);
      person.motion.yields = true;
      person.motion.start_time = std::max(0.0, s / 0.5 - offset / person.motion.speed + rng.uniform(-2.0, 2.0));
      sc.obstacles.push_back(person);
    }
  }
  return sc;
}

}  // namespace agv::sim
