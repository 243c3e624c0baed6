#include "sim/random_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "agv/global_path.hpp"
#include "sim/footprint.hpp"
#include "sim/rng.hpp"

namespace agv::sim {

Status RandomScenarioConfig::validate() const {
  if (!(aisle_width > 0) || !(aisle_length > goal_distance + 2.0) || !(goal_distance > 2.0))
    return {StatusCode::invalid_argument, "need aisle_width > 0, goal_distance > 2 and aisle_length > goal_distance + 2"};
  if (!(obstacle_radius > 0) || obstacles_min < 0 || obstacles_max < obstacles_min || obstacles_max > 32)
    return {StatusCode::invalid_argument, "need obstacle_radius > 0 and 0 <= obstacles_min <= obstacles_max <= 32"};
  if (!(crossing_probability >= 0 && crossing_probability <= 1) || !(cart_probability >= 0 && cart_probability <= 1) ||
      !(moving_probability >= 0 && moving_probability <= 1) || !(curve_probability >= 0 && curve_probability <= 1))
    return {StatusCode::invalid_argument, "probabilities must lie in [0, 1]"};
  if (!(same_way_probability >= 0 && same_way_probability <= 1)) return {StatusCode::invalid_argument, "probabilities must lie in [0, 1]"};
  if (other_agv_planners.empty()) return {StatusCode::invalid_argument, "other_agv_planners needs at least one planner"};
  for (const std::string& p : other_agv_planners)
    if (p != "blind" && p != "tentacle-rule" && p != "drl" && p != "self")
      return {StatusCode::invalid_argument, "other AGV planner '" + p + "' is not blind | tentacle-rule | drl | self"};
  const double widest = 0.5 * aisle_width + obstacle_radius;  // gap beside an obstacle on the wall
  if (!(min_gap > 0) || min_gap >= widest)
    return {StatusCode::invalid_argument, "min_gap must be positive and leave room for obstacles"};
  return Status::Ok();
}

namespace {

// Of the arc lengths wanted, wanted + 0.5, wanted - 0.5, wanted + 1, ...
// within [first, last], the first where an AGV of `body` at pose_at(s) keeps
// kStartClearance from the scene's obstacles (where they stand at the start),
// the ego and the AGVs placed so far.
template <class PoseAt>
std::optional<double> free_start(const Footprint& body, PoseAt pose_at, double wanted, double first, double last, const Scenario& sc) {
  constexpr double kStartClearance = 0.1;  // [m]
  std::vector<Circle> obstacles;
  for (const ObstacleSpec& o : sc.obstacles) obstacles.push_back({o.position, o.radius});
  std::vector<Pose2> others;
  for (const AgvSpec& a : sc.agvs) others.push_back(a.start);
  auto free_at = [&](double s) {
    return start_overlap(body, kStartClearance, pose_at(s), obstacles, sc.start, others).with == StartOverlap::With::nothing;
  };
  for (int m = 0; 0.5 * m <= last - first + 1e-9; ++m)
    for (const double sign : {1.0, -1.0}) {
      if (m == 0 && sign < 0.0) continue;
      const double s = wanted + sign * 0.5 * m;
      if (s >= first - 1e-9 && s <= last + 1e-9 && free_at(s)) return s;
    }
  return std::nullopt;
}

}  // namespace

Scenario random_scenario(const RandomScenarioConfig& cfg, std::uint64_t seed) {
  Rng rng(seed ^ 0x5ce7a1105ce7a110ULL);
  Scenario sc;
  sc.name = "random-" + std::to_string(seed);
  sc.seed = seed;
  sc.aisle_width = cfg.aisle_width;
  sc.goal_distance = cfg.goal_distance;

  // Path: straight, or straight - arc (radius 2-8 m, 15-90 degrees) - straight,
  // of about aisle_length.
  sc.path.push_back(Vec2{0.0, 0.0});
  if (rng.bernoulli(cfg.curve_probability)) {
    const double first = rng.uniform(1.5, 4.0);
    const double radius = rng.uniform(2.0, 8.0);
    const double angle = rng.uniform(15.0, 90.0) * (rng.bernoulli(0.5) ? 1.0 : -1.0);
    const double arc_len = radius * std::abs(angle) * M_PI / 180.0;
    const double rest = std::max(1.0, cfg.aisle_length - first - arc_len);
    const double h = angle * M_PI / 180.0;
    sc.path.push_back(Vec2{first, 0.0});
    sc.path.push_back(PathArc{radius, angle});
    // The closing straight continues along the arc's end heading; its start is
    // the arc's end point, computed as densify_path will.
    const double side = angle > 0 ? 1.0 : -1.0;
    const Vec2 end{first + radius * std::sin(std::abs(h)), side * radius * (1.0 - std::cos(h))};
    sc.path.push_back(Vec2{end.x + rest * std::cos(h), end.y + rest * std::sin(h)});
  } else {
    sc.path.push_back(Vec2{cfg.aisle_length, 0.0});
  }
  auto dense = densify_path(sc.path, 0.05);
  auto path = GlobalPath::create(*dense, cfg.aisle_width);
  const GlobalPath& gp = *path;

  // Start pose near the path start.
  const double s0 = rng.uniform(0.0, std::max(0.0, gp.length() - cfg.goal_distance - 1.0));
  const double lateral0 = rng.uniform(-cfg.start_lateral, cfg.start_lateral);
  const Vec2 t0 = gp.tangent_at(s0);
  const Vec2 p0 = gp.point_at(s0) + lateral0 * left_normal(t0);
  sc.start = {p0.x, p0.y, std::atan2(t0.y, t0.x) + rng.uniform(-cfg.start_heading, cfg.start_heading)};

  // Obstacles between 1.5 m ahead of the start and the goal. Each leaves at
  // least min_gap on one side; obstacles on opposite sides are far enough
  // apart along the path for the AGV to swing between them.
  const double half = 0.5 * cfg.aisle_width, r = cfg.obstacle_radius;
  // The wider gap beside an obstacle at offset c is (half - r) + |c|.
  const double min_lateral = std::max(0.0, cfg.min_gap - (half - r));
  const double max_lateral = std::max(min_lateral, half - 0.1);  // centre inside the aisle
  const int count = rng.integer(cfg.obstacles_min, cfg.obstacles_max);
  std::vector<std::pair<double, double>> placed;  // (s, lateral)
  for (int tries = 0; static_cast<int>(placed.size()) < count && tries < 200; ++tries) {
    const double s = rng.uniform(s0 + 1.5, s0 + cfg.goal_distance - 0.3);
    const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
    const double lateral = side * rng.uniform(min_lateral, max_lateral);
    bool ok = true;
    for (const auto& [ps, pl] : placed) {
      const bool same_side = (pl > 0) == (lateral > 0);
      if (std::abs(ps - s) < (same_side ? 2.0 * r : 1.8 + 2.0 * r)) ok = false;
    }
    if (!ok) continue;
    placed.emplace_back(s, lateral);
    const Vec2 t = gp.tangent_at(s);
    ObstacleSpec o;
    o.position = gp.point_at(s) + lateral * left_normal(t);
    o.radius = r;
    if (rng.bernoulli(cfg.moving_probability)) {
      const double speed = rng.uniform(-cfg.max_obstacle_speed, cfg.max_obstacle_speed);
      o.motion.velocity = speed * t;
    }
    sc.obstacles.push_back(o);
  }

  // A person crossing: from beyond one wall (hidden by it until stepping
  // in) straight across to beyond the other, somewhere ahead, at a time that
  // makes meeting the AGV likely.
  if (rng.bernoulli(cfg.crossing_probability)) {
    const double s = rng.uniform(s0 + 2.0, s0 + cfg.goal_distance);
    const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
    const Vec2 c = gp.point_at(s), n = left_normal(gp.tangent_at(s));
    ObstacleSpec person;
    person.radius = 0.3;
    person.position = c + (side * (half + 0.4)) * n;
    person.motion.waypoints = {c - (side * (half + 0.4)) * n};
    person.motion.speed = rng.uniform(0.8, 1.3);
    person.motion.start_time = std::max(0.0, (s - s0) / 0.5 - (half + 0.4) / person.motion.speed + rng.uniform(-2.0, 2.0));
    sc.obstacles.push_back(person);
  }
  // A cart ahead, slower than the AGV, along the aisle on one side.
  if (rng.bernoulli(cfg.cart_probability)) {
    const double s = rng.uniform(s0 + 1.5, s0 + 0.5 * cfg.goal_distance);
    const double lateral = (rng.bernoulli(0.5) ? 1.0 : -1.0) * rng.uniform(0.2, std::max(0.2, half - 0.5));
    ObstacleSpec cart;
    cart.radius = 0.4;
    cart.position = gp.point_at(s) + lateral * left_normal(gp.tangent_at(s));
    const double s_end = std::min(gp.length(), s + 8.0);
    cart.motion.waypoints = {gp.point_at(s_end) + lateral * left_normal(gp.tangent_at(s_end))};
    cart.motion.speed = rng.uniform(0.15, 0.3);
    sc.obstacles.push_back(cart);
  }

  // Oncoming AGVs: start beyond the goal on the left half and drive back
  // along the path, offset to their right. Same-way AGVs: start ahead of the
  // ego on the right half and drive on to the aisle's end. A start that
  // would touch an obstacle, the ego or an AGV placed before moves along the
  // aisle, 0.5 m farther, then nearer, then 1 m farther, ... (same-way AGVs
  // no nearer than 1 m ahead of the ego, oncoming ones than its goal); one
  // with no room is left out (no draw depends on it: the rest of the scene
  // stays the same).
  for (int i = 0; i < cfg.other_agvs; ++i) {
    const bool same_way = rng.bernoulli(cfg.same_way_probability);
    const double first_start = same_way ? s0 + 1.0 : s0 + cfg.goal_distance;
    const double last_start = same_way ? gp.length() - 1.0 : gp.length();
    const double offset = (same_way ? -0.4 : 0.5) * half;
    const double direction = same_way ? 1.0 : -1.0;
    const std::string planner =
        cfg.other_agv_planners[static_cast<std::size_t>(rng.uniform() * static_cast<double>(cfg.other_agv_planners.size())) %
                               cfg.other_agv_planners.size()];
    const auto pose_at = [&](double s) {
      const Vec2 t = gp.tangent_at(s), p = gp.point_at(s) + offset * left_normal(t);
      return Pose2{p.x, p.y, std::atan2(direction * t.y, direction * t.x)};
    };
    const double wanted = std::min(last_start, same_way ? s0 + 1.5 + 1.2 * i : s0 + cfg.goal_distance + 1.0 + 1.5 * i);
    const std::optional<double> s_start = free_start(cfg.body, pose_at, wanted, first_start, last_start, sc);
    if (!s_start) continue;
    AgvSpec a;
    for (double s = *s_start; same_way ? s < gp.length() + 2.0 : s > -2.0; s += 0.5 * direction) {
      const double sc_s = std::clamp(s, 0.0, gp.length());
      const Vec2 t = gp.tangent_at(sc_s);
      a.path.push_back(gp.point_at(sc_s) + (s - sc_s) * t + offset * left_normal(t));
    }
    a.start = pose_at(*s_start);
    a.speed = cfg.other_agv_speed;
    a.planner = planner;
    sc.agvs.push_back(std::move(a));
  }
  return sc;
}

}  // namespace agv::sim
