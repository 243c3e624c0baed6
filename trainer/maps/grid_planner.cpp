#include "maps/grid_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "config/yaml_section.hpp"

namespace agv::maps {
namespace {

// The coarse grid over the map's extent; a cell's clearance is a lower bound
// of the clearance anywhere in it (clearance changes by at most the distance
// moved, and a cell's corners lie half a diagonal from its centre).
struct Coarse {
  int nx = 0, ny = 0;
  double cell = 0.1;
  Vec2 origin;
  std::vector<float> clearance;

  Vec2 centre(int i) const { return {origin.x + (i % nx + 0.5) * cell, origin.y + (i / nx + 0.5) * cell}; }
  int index_of(Vec2 p) const {
    const int x = static_cast<int>(std::floor((p.x - origin.x) / cell)), y = static_cast<int>(std::floor((p.y - origin.y) / cell));
    return x < 0 || y < 0 || x >= nx || y >= ny ? -1 : y * nx + x;
  }
};

// At most this many planning cells: a map of a whole site is planned on a
// coarser grid rather than with gigabytes of search state.
constexpr double kMaxPlanningCells = 16e6;

Coarse coarse_grid(const MapWorld& world, double cell) {
  const OccupancyMap& map = world.map();
  Coarse g;
  const double area = map.width() * map.resolution() * map.height() * map.resolution();
  g.cell = std::max({cell, map.resolution(), std::sqrt(area / kMaxPlanningCells)});
  g.origin = map.origin();
  g.nx = std::max(1, static_cast<int>(std::floor(map.width() * map.resolution() / g.cell)));
  g.ny = std::max(1, static_cast<int>(std::floor(map.height() * map.resolution() / g.cell)));
  g.clearance.resize(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny));
  const double half_diagonal = 0.5 * std::sqrt(2.0) * g.cell;
  for (int i = 0; i < g.nx * g.ny; ++i)
    g.clearance[static_cast<std::size_t>(i)] = static_cast<float>(std::max(0.0, world.clearance(g.centre(i)) - half_diagonal));
  return g;
}

}  // namespace

std::string point_text(Vec2 p) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) of "(" + std::string.
  std::string text = "(";
  text += config::plain(std::round(p.x * 100) / 100);
  text += ", ";
  text += config::plain(std::round(p.y * 100) / 100);
  return text += ")";
}

Status GridPlannerConfig::validate() const {
  if (!(cell > 0.0 && cell <= 2.0) || !(robot_radius >= 0.0) || !(preferred_clearance > 0.0) || !(clearance_weight >= 0.0))
    return {StatusCode::invalid_argument, "grid planner: need cell in (0, 2] m, robot_radius >= 0, preferred_clearance > 0, clearance_weight >= 0"};
  return {};
}

Result<std::vector<Vec2>> plan_grid_path(const MapWorld& world, Vec2 from, Vec2 to, const GridPlannerConfig& cfg) {
  if (Status s = cfg.validate(); !s.ok()) return s;
  const Coarse g = coarse_grid(world, cfg.cell);
  auto check_end = [&](Vec2 p, const char* name) -> Status {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || g.index_of(p) < 0)
      return {StatusCode::invalid_argument, std::string(name) + " " + point_text(p) + " lies outside the map"};
    const double c = world.clearance(p);
    if (c < cfg.robot_radius)
      return {StatusCode::invalid_argument, std::string(name) + " " + point_text(p) + " is " + config::plain(std::round(c * 100) / 100) +
                                                " m from the nearest wall or unknown cell; the AGV needs " + config::plain(cfg.robot_radius) + " m"};
    return {};
  };
  if (Status s = check_end(from, "the start"); !s.ok()) return s;
  if (Status s = check_end(to, "the goal"); !s.ok()) return s;
  const int start = g.index_of(from), goal = g.index_of(to);
  // The end cells themselves may be a little tighter than the bound says.
  auto open = [&](int i) { return i == start || i == goal || g.clearance[static_cast<std::size_t>(i)] >= cfg.robot_radius; };
  auto step_factor = [&](int i) {
    return 1.0 + cfg.clearance_weight * std::max(0.0, 1.0 - g.clearance[static_cast<std::size_t>(i)] / cfg.preferred_clearance);
  };

  const std::size_t n = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<bool> done(n, false);
  using Item = std::pair<double, int>;  // (cost + heuristic, cell)
  std::priority_queue<Item, std::vector<Item>, std::greater<>> frontier;
  const Vec2 goal_centre = g.centre(goal);
  auto heuristic = [&](int i) { return norm(g.centre(i) - goal_centre); };
  cost[static_cast<std::size_t>(start)] = 0.0;
  frontier.emplace(heuristic(start), start);
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!frontier.empty()) {
    const int i = frontier.top().second;
    frontier.pop();
    if (done[static_cast<std::size_t>(i)]) continue;
    done[static_cast<std::size_t>(i)] = true;
    if (i == goal) break;
    const int x = i % g.nx, y = i / g.nx;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (nx < 0 || ny < 0 || nx >= g.nx || ny >= g.ny) continue;
      const int j = ny * g.nx + nx;
      if (done[static_cast<std::size_t>(j)] || !open(j)) continue;
      if (k >= 4 && (!open(y * g.nx + nx) || !open(ny * g.nx + x))) continue;  // no corner cutting
      const double c = cost[static_cast<std::size_t>(i)] + (k >= 4 ? std::sqrt(2.0) : 1.0) * g.cell * step_factor(j);
      if (c < cost[static_cast<std::size_t>(j)]) {
        cost[static_cast<std::size_t>(j)] = c;
        parent[static_cast<std::size_t>(j)] = i;
        frontier.emplace(c + heuristic(j), j);
      }
    }
  }
  if (!done[static_cast<std::size_t>(goal)])
    return Status{StatusCode::invalid_argument, "no route from " + point_text(from) + " to " + point_text(to) + " keeping " +
                                                    config::plain(cfg.robot_radius) + " m from walls and unknown cells"};
  std::vector<Vec2> route;
  for (int i = goal; i != -1; i = parent[static_cast<std::size_t>(i)]) route.push_back(g.centre(i));
  std::reverse(route.begin(), route.end());
  if (norm(from - to) < 1e-9) return Status{StatusCode::invalid_argument, "the start and the goal are the same point"};
  if (route.size() < 3) return std::vector<Vec2>{from, to};
  route.front() = from;
  route.back() = to;
  return route;
}

}  // namespace agv::maps
