#include "eval/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/random_scenario.hpp"

namespace agv::eval {

policies::Command PlannerPolicy::act(const policies::PolicyInput& in) {
  const Decision d = planner_.decide(in.scan, in.pose, in.path, planner_.last_speed(), in.goal_s);
  decision_us_.push_back(d.timings.total_us);
  return {d.curvature, d.speed, d.tentacle};
}

EpisodeMetrics measure(const sim::Environment& initial, const EpisodeRecord& rec) {
  EpisodeMetrics m;
  m.outcome = rec.outcome;
  m.steps = rec.steps;
  m.reward = rec.reward.total();
  m.min_clearance = std::numeric_limits<double>::infinity();
  double sum2 = 0.0;
  const Box body = initial.config().body.body_box();
  std::vector<sim::MovingCircle> obstacles(initial.obstacles().begin(), initial.obstacles().end());
  const double dt = initial.config().dt;
  for (std::size_t i = 0; i < rec.trajectory.size(); ++i) {
    const Pose2& p = rec.trajectory[i];
    const double lateral = std::abs(initial.path().project(p.position()).lateral);
    m.max_lateral = std::max(m.max_lateral, lateral);
    sum2 += lateral * lateral;
    if (i > 0) m.path_length += norm(p.position() - rec.trajectory[i - 1].position());
    for (const sim::MovingCircle& o : obstacles) {
      // Obstacles move with constant velocity: where they were at step i.
      const Vec2 c = to_body(p, o.circle.center + (dt * static_cast<double>(i)) * o.velocity);
      const double dx = std::max({body.x_min - c.x, 0.0, c.x - body.x_max});
      const double dy = std::max({body.y_min - c.y, 0.0, c.y - body.y_max});
      m.min_clearance = std::min(m.min_clearance, std::hypot(dx, dy) - o.circle.radius);
    }
  }
  m.rms_lateral = std::sqrt(sum2 / static_cast<double>(std::max<std::size_t>(1, rec.trajectory.size())));
  if (!std::isfinite(m.min_clearance)) m.min_clearance = 0.0;
  return m;
}

EvalSummary summarize(std::vector<EpisodeMetrics> episodes) {
  EvalSummary s;
  s.episodes = static_cast<int>(episodes.size());
  if (episodes.empty()) return s;
  const double n = static_cast<double>(episodes.size());
  for (const EpisodeMetrics& e : episodes) {
    s.success_rate += e.outcome == sim::Outcome::success;
    s.collision_rate += e.outcome == sim::Outcome::collision;
    s.edge_rate += e.outcome == sim::Outcome::edge;
    s.timeout_rate += e.outcome == sim::Outcome::timeout;
    s.mean_max_lateral += e.max_lateral;
    s.mean_rms_lateral += e.rms_lateral;
    s.mean_min_clearance += e.min_clearance;
    s.mean_path_length += e.path_length;
    s.mean_steps += e.steps;
    s.mean_reward += e.reward;
  }
  for (double* v : {&s.success_rate, &s.collision_rate, &s.edge_rate, &s.timeout_rate, &s.mean_max_lateral, &s.mean_rms_lateral,
                    &s.mean_min_clearance, &s.mean_path_length, &s.mean_steps, &s.mean_reward})
    *v /= n;
  s.per_episode = std::move(episodes);
  return s;
}

std::vector<sim::Scenario> evaluation_scenarios(const sim::RandomScenarioConfig& cfg, int episodes, std::uint64_t seed) {
  std::vector<sim::Scenario> out;
  for (int i = 0; i < episodes; ++i)
    out.push_back(sim::random_scenario(cfg, (std::uint64_t{1} << 40) + seed * 100003ULL + static_cast<std::uint64_t>(i)));
  return out;
}

Result<EvalSummary> evaluate_model(const std::shared_ptr<const CompiledModel>& model, const std::vector<sim::Scenario>& scenarios,
                                   bool shield, const sim::EnvConfig& env_cfg) {
  PlannerConfig pc;
  pc.spec = state_spec_for(env_cfg);
  pc.shield.enabled = shield;
  std::vector<EpisodeMetrics> episodes;
  for (const sim::Scenario& sc : scenarios) {
    auto env = sim::Environment::create(sc, env_cfg);
    if (!env.ok()) return Status{env.status().code(), sc.name + ": " + env.status().message()};
    auto planner = Planner::create(model, pc);
    if (!planner.ok()) return planner.status();
    PlannerPolicy policy(std::move(planner).value());
    const sim::Environment initial = *env;
    StateBuilder builder(pc.spec);
    const EpisodeRecord rec = run_episode(*env, policy, builder);
    episodes.push_back(measure(initial, rec));
  }
  return summarize(std::move(episodes));
}

}  // namespace agv::eval
