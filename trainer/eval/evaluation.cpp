#include "eval/evaluation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <thread>

#include "eval/agent_drivers.hpp"
#include "policies/apf_policy.hpp"
#include "policies/scripted_policies.hpp"
#include "sim/random_scenario.hpp"

namespace agv::eval {

policies::Command PlannerPolicy::act(const policies::PolicyInput& in) {
  const Decision d = planner_.decide(in.scan, in.pose, in.path, in.speed, in.goal_s, in.stamp);
  return {d.curvature, d.speed, d.tentacle, to_string(d.reason), d.shield_intervened};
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
      // Where the obstacle was at step i.
      const Vec2 c = to_body(p, o.motion.position_at(o.start, dt * static_cast<double>(i)));
      const double dx = std::max({body.x_min - c.x, 0.0, c.x - body.x_max});
      const double dy = std::max({body.y_min - c.y, 0.0, c.y - body.y_max});
      m.min_clearance = std::min(m.min_clearance, std::hypot(dx, dy) - o.circle.radius);
    }
  }
  m.rms_lateral = std::sqrt(sum2 / static_cast<double>(std::max<std::size_t>(1, rec.trajectory.size())));
  if (!std::isfinite(m.min_clearance)) m.min_clearance = 0.0;
  const double s0 = initial.path().project(initial.pose().position()).s;
  m.path_ratio = m.path_length / std::max(1e-6, initial.goal_s() - s0);
  if (rec.outcome == sim::Outcome::success) m.time_s = dt * rec.steps;
  if (rec.contact && rec.contact->kind == sim::Contact::Kind::wall) m.static_collision = true;  // a map's wall
  if (rec.contact && rec.contact->kind == sim::Contact::Kind::obstacle) {
    const auto i = static_cast<std::size_t>(rec.contact->index);
    m.static_collision = i < obstacles.size() && !obstacles[i].motion.moves();
  }
  if (rec.contact) {
    m.contact_with = (m.static_collision || rec.contact->kind != sim::Contact::Kind::obstacle ? "" : "moving ") + rec.contact->with;
    m.contact_bearing_deg = rec.contact->bearing * 180.0 / M_PI;
    m.speed_at_contact = rec.contact->ego_speed;
  }
  m.at_fault_collision = rec.outcome == sim::Outcome::collision && rec.contact && rec.contact->ego_at_fault;
  m.agents_driven = rec.agents_driven, m.agents_arrived = rec.agents_arrived, m.agents_with_contact = rec.agents_with_contact;
  m.agents_at_fault = rec.agents_at_fault;
  m.fleet_run = rec.fleet_run;
  double jerk2 = 0.0;
  for (std::size_t i = 1; i < rec.commands.size(); ++i) {
    const policies::Command &a = rec.commands[i - 1], &b = rec.commands[i];
    m.curvature_change += std::abs(b.curvature - a.curvature);
    const double j = (b.speed * b.speed * b.curvature - a.speed * a.speed * a.curvature) / dt;
    jerk2 += j * j;
  }
  m.rms_jerk = rec.commands.size() > 1 ? std::sqrt(jerk2 / static_cast<double>(rec.commands.size() - 1)) : 0.0;
  // Return to the path: from the first pose past the last obstacle's far side.
  double s_last = -1e9;
  for (const sim::MovingCircle& o : obstacles) s_last = std::max(s_last, initial.path().project(o.circle.center).s + o.circle.radius);
  if (!obstacles.empty()) {
    double travelled = 0.0;
    bool past = false;
    for (std::size_t i = 1; i < rec.trajectory.size(); ++i) {
      const PathProjection p = initial.path().project(rec.trajectory[i].position());
      if (!past && p.s - 0.3 >= s_last) past = true;  // the body's rear has passed it
      if (!past) continue;
      if (std::abs(p.lateral) < 0.05) {
        m.return_distance = travelled;
        break;
      }
      travelled += norm(rec.trajectory[i].position() - rec.trajectory[i - 1].position());
    }
  }
  return m;
}

void note_nearest_at_end(const sim::Environment& last, EpisodeMetrics& m) {
  const Vec2 ego = last.pose().position();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < last.obstacles().size(); ++i) {
    const sim::MovingCircle& o = last.obstacles()[i];
    const double gap = norm(o.circle.center - ego) - o.circle.radius;
    if (gap < best) best = gap, m.nearest_at_end = (o.motion.moves() ? "moving obstacle " : "obstacle ") + std::to_string(i);
  }
  // To another AGV's body, as to an obstacle's rim: two AGVs nose to nose
  // read 0.3 m (the ego's half length), not their centres' 0.6 m, so an AGV
  // that blocks the ego is named before the obstacle beside it.
  const Box body = last.config().body.body_box();  // every AGV's
  for (std::size_t i = 0; i < last.other_agvs().size(); ++i) {
    const Vec2 q = to_body(last.other_agvs()[i].pose, ego);  // 0 inside the box, else to its nearest point
    const double gap = norm(q - Vec2{std::clamp(q.x, body.x_min, body.x_max), std::clamp(q.y, body.y_min, body.y_max)});
    if (gap < best) best = gap, m.nearest_at_end = "agv " + std::to_string(i);
  }
  if (std::isfinite(best)) m.gap_at_end = best;
}

namespace {

// Mean of the finite values (NaN when none).
double finite_mean(const std::vector<EpisodeMetrics>& eps, double EpisodeMetrics::*field) {
  double sum = 0;
  int n = 0;
  for (const EpisodeMetrics& e : eps)
    if (std::isfinite(e.*field)) sum += e.*field, ++n;
  return n ? sum / n : NAN;
}

}  // namespace

EvalSummary summarize(const std::vector<EpisodeMetrics>& episodes, std::vector<double> decision_us) {
  EvalSummary s;
  s.episodes = static_cast<int>(episodes.size());
  if (episodes.empty()) return s;
  const double n = static_cast<double>(episodes.size());
  for (const EpisodeMetrics& e : episodes) {
    s.success_rate += e.outcome == sim::Outcome::success;
    s.collision_rate += e.outcome == sim::Outcome::collision;
    s.edge_rate += e.outcome == sim::Outcome::edge;
    s.timeout_rate += e.outcome == sim::Outcome::timeout;
    s.static_collision_rate += e.static_collision;
    s.at_fault_collision_rate += e.at_fault_collision;
    s.mean_max_lateral += e.max_lateral;
    s.mean_rms_lateral += e.rms_lateral;
    s.mean_min_clearance += e.min_clearance;
    s.mean_path_length += e.path_length;
    s.mean_steps += e.steps;
    s.mean_reward += e.reward;
  }
  for (double* v : {&s.success_rate, &s.collision_rate, &s.static_collision_rate, &s.at_fault_collision_rate, &s.edge_rate, &s.timeout_rate, &s.mean_max_lateral, &s.mean_rms_lateral,
                    &s.mean_min_clearance, &s.mean_path_length, &s.mean_steps, &s.mean_reward})
    *v /= n;
  s.mean_time_s = finite_mean(episodes, &EpisodeMetrics::time_s);
  s.mean_return_distance = finite_mean(episodes, &EpisodeMetrics::return_distance);
  s.mean_curvature_change = finite_mean(episodes, &EpisodeMetrics::curvature_change);
  s.mean_rms_jerk = finite_mean(episodes, &EpisodeMetrics::rms_jerk);
  std::vector<EpisodeMetrics> ok;
  for (const EpisodeMetrics& e : episodes)
    if (e.outcome == sim::Outcome::success) ok.push_back(e);
  s.mean_path_ratio = finite_mean(ok, &EpisodeMetrics::path_ratio);
  int driven = 0, arrived = 0, touched = 0, caused = 0;
  for (const EpisodeMetrics& e : episodes)
    driven += e.agents_driven, arrived += e.agents_arrived, touched += e.agents_with_contact, caused += e.agents_at_fault;
  if (driven > 0) {
    s.agents_arrival_rate = static_cast<double>(arrived) / driven;
    s.agents_contact_rate = static_cast<double>(touched) / driven;
    s.agents_at_fault_contact_rate = static_cast<double>(caused) / driven;
  }
  int fleet = 0, fleet_arrived = 0;
  for (const EpisodeMetrics& e : episodes)
    if (e.fleet_run && e.agents_driven > 0) fleet += 1 + e.agents_driven, fleet_arrived += (e.outcome == sim::Outcome::success) + e.agents_arrived;
  if (fleet > 0) s.fleet_arrival_rate = static_cast<double>(fleet_arrived) / fleet;
  if (!decision_us.empty()) {
    std::sort(decision_us.begin(), decision_us.end());
    s.decision_p50_us = decision_us[decision_us.size() / 2];
    s.decision_p99_us = decision_us[static_cast<std::size_t>(0.99 * static_cast<double>(decision_us.size() - 1))];
  }
  return s;
}

std::vector<sim::Scenario> evaluation_scenarios(const sim::RandomScenarioConfig& cfg, int episodes, std::uint64_t seed) {
  std::vector<sim::Scenario> out;
  for (int i = 0; i < episodes; ++i)
    out.push_back(sim::random_scenario(cfg, (std::uint64_t{1} << 40) + seed * 100003ULL + static_cast<std::uint64_t>(i)));
  return out;
}

std::vector<std::string> planner_names() { return {"drl", "drl+shield", "tentacle-rule", "apf"}; }

Result<PolicyFactory> planner_factory(const std::string& name, const std::shared_ptr<const CompiledModel>& model,
                                      const sim::EnvConfig& env_cfg) {
  const StateSpec spec = sim::state_spec_for(env_cfg);
  if (name == "tentacle-rule")
    return PolicyFactory([spec]() -> Result<std::unique_ptr<policies::Policy>> { return policies::make_tentacle_rule_policy(spec, {}); });
  if (name == "apf")
    return PolicyFactory([spec]() -> Result<std::unique_ptr<policies::Policy>> { return policies::make_apf_policy(spec, {}); });
  if (name == "drl" || name == "drl+shield") {
    if (!model) return Status{StatusCode::invalid_argument, name + " needs a model"};
    PlannerConfig pc;
    pc.spec = spec;
    // drl judges the policy itself; drl+shield drives as a vehicle does (shield, recovery, backing up).
    pc.shield.enabled = pc.recovery.enabled = pc.back_up.enabled = pc.give_way.enabled = name == "drl+shield";
    if (auto check = Planner::create(model, pc); !check.ok()) return check.status();
    return PolicyFactory([model, pc]() -> Result<std::unique_ptr<policies::Policy>> {
      auto planner = Planner::create(model, pc);
      if (!planner.ok()) return planner.status();
      return std::unique_ptr<policies::Policy>(std::make_unique<PlannerPolicy>(std::move(planner).value()));
    });
  }
  return Status{StatusCode::invalid_argument, "unknown planner '" + name + "' (drl, drl+shield, tentacle-rule, apf, all)"};
}

namespace {

// One scenario's episode with a fresh policy: what evaluate() keeps of it.
struct ScenarioRun {
  EpisodeMetrics metrics;
  EpisodeRecord record;
};

Result<ScenarioRun> run_scenario(const PolicyFactory& make_policy, const sim::Scenario& sc, const sim::EnvConfig& env_cfg,
                                 const std::shared_ptr<const CompiledModel>& shipped, const EpisodeOptions& opts) {
  auto env = sim::Environment::create(sc, env_cfg);
  if (!env.ok()) return Status{env.status().code(), sc.name + ": " + env.status().message()};
  AGV_RETURN_IF_ERROR(attach_agent_drivers(*env, sc, shipped, &make_policy));
  auto policy = make_policy();
  if (!policy.ok()) return policy.status();
  const sim::Environment initial = *env;
  StateBuilder builder(sim::state_spec_for(env_cfg));
  ScenarioRun run;
  run.record = run_episode(*env, **policy, builder, opts);
  run.metrics = measure(initial, run.record);
  note_nearest_at_end(*env, run.metrics);
  return run;
}

}  // namespace

Result<EvalSummary> evaluate(const PolicyFactory& make_policy, const std::vector<sim::Scenario>& scenarios, const sim::EnvConfig& env_cfg,
                             std::vector<EpisodeRecord>* records, const EpisodeOptions& opts, int jobs) {
  const std::shared_ptr<const CompiledModel> shipped = shipped_model_if_used(scenarios);
  // Each thread takes the next scenario not yet taken; every episode runs
  // alone with its own policy and environment, so the results are a serial
  // run's whatever the thread count. After a failure no new scenario starts.
  std::vector<std::optional<Result<ScenarioRun>>> runs(scenarios.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  const auto work = [&] {
    while (!failed) {
      const std::size_t i = next++;  // a scenario taken is run: those before a failure all finish
      if (i >= scenarios.size()) return;
      runs[i].emplace(run_scenario(make_policy, scenarios[i], env_cfg, shipped, opts));
      if (!runs[i]->ok()) failed = true;
    }
  };
  const std::size_t threads = std::min<std::size_t>(std::max(jobs, 1), std::max<std::size_t>(scenarios.size(), 1));
  {
    std::vector<std::jthread> pool;
    for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
  }
  std::vector<EpisodeMetrics> episodes;
  std::vector<double> decisions;
  for (std::optional<Result<ScenarioRun>>& run : runs) {
    if (!run) break;  // not started: a failure comes before it
    if (!run->ok()) return run->status();  // the first failure in scenario order
    ScenarioRun& r = run->value();
    episodes.push_back(r.metrics);
    decisions.insert(decisions.end(), r.record.decision_us.begin(), r.record.decision_us.end());
    if (records) records->push_back(std::move(r.record));
  }
  EvalSummary summary = summarize(episodes, std::move(decisions));
  summary.per_episode = std::move(episodes);
  return summary;
}

Result<EvalSummary> evaluate_model(const std::shared_ptr<const CompiledModel>& model, const std::vector<sim::Scenario>& scenarios,
                                   bool shield, const sim::EnvConfig& env_cfg) {
  auto factory = planner_factory(shield ? "drl+shield" : "drl", model, env_cfg);
  if (!factory.ok()) return factory.status();
  return evaluate(*factory, scenarios, env_cfg);
}

}  // namespace agv::eval
