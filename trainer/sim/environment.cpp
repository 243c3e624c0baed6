#include "sim/environment.hpp"

#include <cmath>

#include "config/yaml_section.hpp"
#include "sim/completion.hpp"
#include "agv/kinematics.hpp"

namespace agv::sim {
namespace {

// Attribution of a contact to a mover that went from `before` to `after` at
// `speed` this step: it caused it when it moved towards what it met; standing
// still, or moving away, it was hit (edges and static obstacles never move,
// so touching one is always the mover's doing: callers check that first).
bool moved_towards(Vec2 before, Vec2 after, double speed, Vec2 other) {
  return speed != 0.0 && dot(after - before, other - before) > 0.0;
}

}  // namespace

StateSpec state_spec_for(const EnvConfig& cfg) {
  StateSpec spec;
  spec.laser = cfg.laser;
  spec.zones = cfg.zones;
  spec.speed_max = cfg.speed;
  spec.version = cfg.state_version;
  return spec;
}

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::running: return "running";
    case Outcome::success: return "success";
    case Outcome::collision: return "collision";
    case Outcome::edge: return "edge";
    case Outcome::timeout: return "timeout";
  }
  return "unknown";
}

Result<GlobalPath> build_global_path(const std::vector<PathItem>& items, double aisle_width, const EnvConfig& cfg) {
  auto dense = densify_path(items, cfg.path_spacing);
  if (!dense.ok()) return dense.status();
  auto smooth = smooth_path(*dense, cfg.smoother);
  if (!smooth.ok()) return smooth.status();
  return GlobalPath::create(*smooth, aisle_width);
}

Result<Environment> Environment::create(const Scenario& sc, const EnvConfig& cfg) {
  if (Status s = cfg.laser.validate(); !s.ok()) return s;
  if (Status s = cfg.zones.validate(); !s.ok()) return s;
  if (!(cfg.dt > 0) || !(cfg.speed > 0)) return Status{StatusCode::invalid_argument, "dt and speed must be positive"};
  auto path = build_global_path(sc.path, sc.aisle_width, cfg);
  if (!path.ok()) return Status{path.status().code(), "path: " + path.status().message()};
  Environment env(cfg, std::move(path).value());

  for (const AgvSpec& a : sc.agvs) {
    auto p = build_global_path(a.path, sc.aisle_width, cfg);
    if (!p.ok()) return Status{p.status().code(), "agv path: " + p.status().message()};
    env.agvs_.push_back({a.start, std::move(p).value(), a.speed, nullptr});
  }
  for (const ObstacleSpec& o : sc.obstacles) env.obstacles_.push_back({{o.position, o.radius}, o.motion, o.position});

  if (!sc.start.finite())
    return Status{StatusCode::invalid_argument, "start pose is not finite"};
  env.pose_ = sc.start;
  env.map_ = sc.map;
  // The start must make sense: inside the aisle, on the path's first part.
  const PathProjection start = env.path_.project(sc.start.position());
  if (!(std::abs(start.lateral) < 0.5 * sc.aisle_width))
    return Status{StatusCode::invalid_argument, "the start lies " + config::plain(std::abs(start.lateral)) +
                                                    " m from the path, outside the aisle (half width " + config::plain(0.5 * sc.aisle_width) + " m)"};
  const double s0 = start.s;
  env.goal_s_ = sc.goal_distance > 0.0 ? s0 + sc.goal_distance : env.path_.length();
  if (env.goal_s_ > env.path_.length() + 1e-9)
    return Status{StatusCode::invalid_argument, "the goal (" + std::to_string(sc.goal_distance) +
                                                    " m ahead of the start) lies beyond the path end"};
  if (!(env.goal_s_ > s0 + 0.5)) return Status{StatusCode::invalid_argument, "the goal lies less than 0.5 m ahead of the start"};
  env.max_steps_ = sc.max_steps > 0 ? sc.max_steps
                                    : static_cast<int>(std::ceil(cfg.timeout_factor * (env.goal_s_ - s0) / (cfg.speed * cfg.dt)));
  env.rng_.reseed(sc.seed);
  env.gather_geometry();

  for (std::size_t i = 0; i < env.circles_.size(); ++i)
    if (overlaps(cfg.body, env.pose_, env.circles_[i]))
      return Status{StatusCode::invalid_argument, "the start pose overlaps obstacle " + std::to_string(i)};
  for (std::size_t i = 0; i < env.wall_count_; ++i)
    if (overlaps(cfg.body, env.pose_, env.segments_[i]))
      return Status{StatusCode::invalid_argument, env.map_ ? "the start pose touches a wall of the map" : "the start pose touches an aisle edge"};
  // The other AGVs must start clear as well: one inside an obstacle or
  // another AGV would stand halted from its first step, a contact nobody made.
  std::vector<Pose2> placed;  // the other AGVs checked so far
  for (std::size_t i = 0; i < env.agvs_.size(); ++i) {
    const Pose2& p = env.agvs_[i].pose;
    const std::string agv = "agvs[" + std::to_string(i) + "]";
    if (!p.finite()) return Status{StatusCode::invalid_argument, agv + ": start pose is not finite"};
    const StartOverlap hit = start_overlap(cfg.body, 0.0, p, env.circles_, env.pose_, placed);
    switch (hit.with) {
      case StartOverlap::With::nothing: break;
      case StartOverlap::With::obstacle: return Status{StatusCode::invalid_argument, agv + " starts overlapping obstacle " + std::to_string(hit.index)};
      case StartOverlap::With::ego: return Status{StatusCode::invalid_argument, agv + " starts overlapping the AGV's start pose"};
      case StartOverlap::With::agv: return Status{StatusCode::invalid_argument, agv + " starts overlapping agvs[" + std::to_string(hit.index) + "]"};
    }
    placed.push_back(p);
  }
  return env;
}

std::span<const Segment> Environment::walls_near(Vec2 p, double radius, std::vector<Segment>& out) const {
  const std::size_t first = out.size();
  if (!map_) {
    out.insert(out.end(), path_.edges().begin(), path_.edges().end());
  } else {
    wall_ids_.clear();
    map_->walls_near(p, radius, wall_ids_);
    for (const std::uint32_t i : wall_ids_) out.push_back(map_->walls()[i]);
  }
  return std::span<const Segment>(out).subspan(first);
}

void Environment::gather_geometry() {
  circles_.clear();
  for (const MovingCircle& m : obstacles_) circles_.push_back(m.circle);
  segments_.clear();
  wall_count_ = walls_near(pose_.position(), cfg_.laser.range_max + cfg_.body.length, segments_).size();
  for (const OtherAgv& a : agvs_)
    if (present(a))
      for (const Segment& s : cfg_.body.sides(a.pose)) segments_.push_back(s);
}

void Environment::move_others() {
  const double t = cfg_.dt * static_cast<double>(steps_ + 1);  // the time this step ends at
  for (MovingCircle& m : obstacles_) {
    const Vec2 before = m.circle.center;
    if (m.motion.waypoints.empty()) {
      if (t > m.motion.start_time) m.circle.center = m.circle.center + cfg_.dt * m.motion.velocity;
    } else {
      m.circle.center = m.motion.position_at(m.start, t - m.waited);
    }
    if (m.motion.yields && near_an_agv(m.circle)) m.circle.center = before, m.waited += cfg_.dt;
  }
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    OtherAgv& a = agvs_[i];
    a.before = a.pose.position();
    if (a.driver) {
      if (a.arrived || a.path.project(a.pose.position()).s >= a.path.length() - kArrivalTolerance) {
        a.arrived = true, a.speed_now = 0.0;
        continue;
      }
      const DriveCommand c = drive_agent(i);
      a.pose = drive_arc(a.pose, c.curvature, c.speed * cfg_.dt);
      a.speed_now = c.speed;
      continue;
    }
    const PathProjection proj = a.path.project(a.pose.position());
    if (proj.s >= a.path.length()) continue;  // parked at its path end
    const Vec2 target = to_body(a.pose, a.path.point_at(proj.s + cfg_.other_agv_lookahead));
    const double curvature = 2.0 * target.y / std::max(1e-6, norm2(target));
    a.pose = drive_arc(a.pose, curvature, a.speed * cfg_.dt);
    a.speed_now = a.speed;
  }
}

bool Environment::near_an_agv(const Circle& c) const {
  const Circle wider{c.center, c.radius + 0.1};
  if (ego_present() && overlaps(cfg_.body, pose_, wider)) return true;
  for (const OtherAgv& a : agvs_)
    if (present(a) && overlaps(cfg_.body, a.pose, wider)) return true;
  return false;
}

void Environment::set_driver(std::size_t i, std::shared_ptr<AgentDriver> driver) {
  if (i < agvs_.size()) agvs_[i].driver = std::move(driver);
}

// A driven AGV: its own scan (obstacles, aisle edges, the ego and the other
// AGVs), its planner's command, then its safety stop.
DriveCommand Environment::drive_agent(std::size_t i) {
  OtherAgv& a = agvs_[i];
  if (a.halted) return {};
  std::vector<Segment> seen;
  walls_near(a.pose.position(), cfg_.laser.range_max + cfg_.body.length, seen);
  if (ego_present())
    for (const Segment& s : cfg_.body.sides(pose_)) seen.push_back(s);
  for (std::size_t j = 0; j < agvs_.size(); ++j)
    if (j != i && present(agvs_[j]))
      for (const Segment& s : cfg_.body.sides(agvs_[j].pose)) seen.push_back(s);
  std::vector<float> ranges(static_cast<std::size_t>(cfg_.laser.beams));
  scanner_.scan(a.pose, circles_, seen, &rng_, ranges);
  DriveCommand c = a.driver->drive({a.pose, a.speed_now, a.path, ranges, a.path.length(), time_s()});
  if (!std::isfinite(c.curvature) || !std::isfinite(c.speed) || c.speed < -a.speed) c = {};  // backing up no faster than it cruises
  if (protective_field_blocked(field_, cfg_.body, cfg_.laser, ranges, c.speed)) c.speed = 0.0;
  if (c.speed < 0.0 && rear_field_blocked(static_cast<int>(i), -c.speed * cfg_.dt + field_.margin)) c.speed = 0.0;
  return c;
}

// The rear safety field of AGV `agv` (kEgo: the ego), a scanner behind as
// AGVs that reverse have: its body `distance` further back touches something.
bool Environment::rear_field_blocked(int agv, double distance) const {
  const Pose2 back = drive_arc(agv == kEgo ? pose_ : agvs_[static_cast<std::size_t>(agv)].pose, 0.0, -distance);
  for (const Circle& c : circles_)
    if (overlaps(cfg_.body, back, c)) return true;
  if (agv != kEgo && ego_present() && overlaps(cfg_.body, back, cfg_.body, pose_)) return true;
  for (std::size_t j = 0; j < agvs_.size(); ++j)
    if (static_cast<int>(j) != agv && present(agvs_[j]) && overlaps(cfg_.body, back, cfg_.body, agvs_[j].pose)) return true;
  for (std::size_t k = 0; k < wall_count_; ++k)
    if (overlaps(cfg_.body, back, segments_[k])) return true;
  return false;
}

void Environment::record_agent_contacts() {
  struct Hit {
    Contact::Kind kind;
    int index;
    bool at_fault;
  };
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    OtherAgv& a = agvs_[i];
    if (a.halted || !present(a)) continue;
    auto at_fault = [&](Vec2 other) { return moved_towards(a.before, a.pose.position(), a.speed_now, other); };
    std::optional<Hit> hit;
    for (std::size_t k = 0; k < circles_.size() && !hit; ++k)
      if (overlaps(cfg_.body, a.pose, circles_[k]))
        hit = Hit{Contact::Kind::obstacle, static_cast<int>(k), !obstacles_[k].motion.moves() || at_fault(circles_[k].center)};
    for (std::size_t j = 0; j < agvs_.size() && !hit; ++j)
      if (j != i && present(agvs_[j]) && overlaps(cfg_.body, a.pose, cfg_.body, agvs_[j].pose))
        hit = Hit{Contact::Kind::agv, static_cast<int>(j), at_fault(agvs_[j].pose.position())};
    std::vector<Segment> walls;
    for (const Segment& w : walls_near(a.pose.position(), cfg_.body.length, walls))
      if (!hit && overlaps(cfg_.body, a.pose, w)) hit = Hit{map_ ? Contact::Kind::wall : Contact::Kind::edge, -1, true};
    if (hit && !a.touching) {
      agent_contacts_.push_back({static_cast<int>(i), hit->kind, hit->index, steps_, a.pose.position(), hit->at_fault});
      if (a.driver) a.halted = true;
    }
    a.touching = hit.has_value();
  }
}

void Environment::scan(std::span<float> ranges) { scanner_.scan(pose_, circles_, segments_, &rng_, ranges); }

ZoneContacts Environment::zone_contacts(double curvature) const {
  const ZoneConfig& z = cfg_.zones;
  const double reach = z.warning.length + 0.5 * z.warning.width;
  ZoneContacts c;
  auto test = [&](const auto& shape_body, bool& in_collision, bool& in_warning) {
    in_collision = in_collision || hits(free_length(curvature, z.collision, shape_body), z.collision);
    in_warning = in_warning || hits(free_length(curvature, z.warning, shape_body), z.warning);
  };
  for (const Circle& circle : circles_) {
    if (norm(circle.center - pose_.position()) - circle.radius > reach) continue;
    test(Circle{to_body(pose_, circle.center), circle.radius}, c.collision_obstacle, c.warning_obstacle);
  }
  // The aisle edges are D_edge (walls, or on a map the lane's lines); all
  // else is an obstacle: the map's walls and the other AGVs.
  auto test_segments = [&](std::span<const Segment> segments, bool edge) {
    for (const Segment& s : segments) {
      if (distance_to_segment(pose_.position(), s) > reach) continue;
      const Segment body{to_body(pose_, s.a), to_body(pose_, s.b)};
      if (edge) test(body, c.collision_edge, c.warning_edge);
      else test(body, c.collision_obstacle, c.warning_obstacle);
    }
  };
  const std::span<const Segment> segments(segments_);
  test_segments(path_.edges(), true);
  test_segments(map_ ? segments : segments.subspan(wall_count_), false);
  return c;
}

bool Environment::completed(const Pose2& before) const {
  // Eq. (1), and near p_target: crossing the target's line far from the
  // aisle is not an arrival.
  const Vec2 target = path_.point_at(goal_s_);
  const double tolerance = 0.5 * path_.aisle_width() + cfg_.body.length;
  return avoidance_complete(pose_.position(), before.position(), target, path_.tangent_at(goal_s_)) &&
         norm(pose_.position() - target) <= tolerance;
}

StepResult Environment::step(double curvature, double speed) {
  StepResult r;
  if (outcome_ != Outcome::running) {
    r.outcome = outcome_;
    return r;
  }
  if (!std::isfinite(curvature) || !std::isfinite(speed)) curvature = 0.0, speed = 0.0;  // unusable command: stop
  if (speed < 0.0 && rear_field_blocked(kEgo, -speed * cfg_.dt + field_.margin)) speed = 0.0;
  const RewardConfig& w = cfg_.reward;
  r.zone = classify(zone_contacts(curvature));
  // r^D scores the tentacle the AGV follows; a stopped AGV follows none (and
  // must not earn the "clear" bonus by standing still).
  r.reward.zone = speed > 0.0 ? w.w_zone * zone_reward(r.zone) : 0.0;
  r.reward.wait = speed > 0.0 ? 0.0 : -w.stop_cost;

  const Pose2 before = pose_;
  const PathProjection p0 = path_.project(before.position());
  move_others();
  pose_ = drive_arc(pose_, curvature, speed * cfg_.dt);
  speed_ = speed;
  ++steps_;
  gather_geometry();
  record_agent_contacts();

  const PathProjection p1 = path_.project(pose_.position());
  const double full_step = cfg_.speed * cfg_.dt;
  r.reward.tangent = w.w_tangent * (p1.s - p0.s) / full_step;
  r.reward.normal = -w.w_normal * (std::abs(p1.lateral) - std::abs(p0.lateral)) / full_step;
  r.reward.lateral = -w.lateral_cost * std::min(1.0, std::abs(p1.lateral) / (0.5 * path_.aisle_width()));

  auto at_fault = [&](Vec2 other) { return moved_towards(before.position(), pose_.position(), speed, other); };
  auto contact = [&](Outcome o, Contact::Kind kind, int index, std::string with, bool fault, Vec2 other) {
    outcome_ = o;
    const Vec2 seen = to_body(pose_, other);
    contact_ = Contact{kind, index, std::move(with), pose_.position(), fault, std::atan2(seen.y, seen.x), speed};
    r.reward.collision = w.collision;
  };
  for (std::size_t i = 0; i < circles_.size() && outcome_ == Outcome::running; ++i)
    if (overlaps(cfg_.body, pose_, circles_[i]))
      contact(Outcome::collision, Contact::Kind::obstacle, static_cast<int>(i), "obstacle " + std::to_string(i),
              !obstacles_[i].motion.moves() || at_fault(circles_[i].center), circles_[i].center);
  for (std::size_t i = 0; i < agvs_.size() && outcome_ == Outcome::running; ++i)
    if (overlaps(cfg_.body, pose_, cfg_.body, agvs_[i].pose))
      contact(Outcome::collision, Contact::Kind::agv, static_cast<int>(i), "agv " + std::to_string(i), at_fault(agvs_[i].pose.position()),
              agvs_[i].pose.position());
  for (std::size_t i = 0; i < wall_count_ && outcome_ == Outcome::running; ++i)
    if (overlaps(cfg_.body, pose_, segments_[i])) {
      const Vec2 nearest = closest_point_on_segment(pose_.position(), segments_[i]);
      if (map_) contact(Outcome::collision, Contact::Kind::wall, -1, "wall", true, nearest);
      else contact(Outcome::edge, Contact::Kind::edge, -1, "edge", true, nearest);
    }

  if (outcome_ == Outcome::running && completed(before)) outcome_ = Outcome::success;
  if (outcome_ == Outcome::running && steps_ >= max_steps_) outcome_ = Outcome::timeout;
  r.outcome = outcome_;
  return r;
}

bool Environment::step_fleet() {
  if (outcome_ != Outcome::success || steps_ >= fleet_max_steps()) return false;
  bool running = false;
  for (const OtherAgv& a : agvs_) running = running || (a.driver && !a.arrived && !a.halted);
  if (!running) return false;
  fleet_run_ = true;
  move_others();
  ++steps_;
  gather_geometry();
  record_agent_contacts();
  return true;
}

int Environment::fleet_max_steps() const {
  int limit = max_steps_;
  for (const OtherAgv& a : agvs_)
    if (a.driver)
      limit = std::max(limit, static_cast<int>(std::ceil(cfg_.timeout_factor * a.path.length() / (std::max(1e-3, a.speed) * cfg_.dt))));
  return limit;
}

}  // namespace agv::sim
