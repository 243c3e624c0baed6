#include "eval/episode.hpp"

#include <algorithm>
#include <chrono>

namespace agv::eval {

namespace {

FanSnapshot snapshot(const sim::Environment& env, const TentacleFamily& fam, int chosen) {
  FanSnapshot f;
  f.pose = env.pose();
  f.chosen = chosen;
  for (int k = 0; k < fam.n; ++k) {
    f.curvatures.push_back(fam.curvature(k));
    f.classes.push_back(classify(env.zone_contacts(fam.curvature(k))));
  }
  return f;
}

FreeView free_view(const StateBuilder& builder, double curvature) {
  FreeView v;
  v.free_ds = builder.free_lengths_for(curvature).collision;
  const TentacleFamily& fam = builder.spec().tentacles;
  for (int k = 0; k < fam.n; ++k) v.best_free_ds = std::max(v.best_free_ds, builder.free_lengths_for(fam.curvature(k)).collision);
  const auto r = builder.sector_range();
  v.nearest = r.empty() ? 0.0 : *std::min_element(r.begin(), r.end());
  return v;
}

}  // namespace

EpisodeRecord run_episode(sim::Environment& env, policies::Policy& policy, StateBuilder& builder,
                          const EpisodeOptions& opts) {
  EpisodeRecord rec;
  std::vector<float> ranges(builder.spec().laser.beams);
  std::vector<float> state(builder.spec().size());
  rec.trajectory.push_back(env.pose());
  auto record_frame = [&] {
    if (!opts.record_frames) return;
    SceneFrame f;
    for (const sim::MovingCircle& m : env.obstacles()) f.obstacles.push_back(m.circle);
    for (const sim::OtherAgv& a : env.other_agvs()) f.agvs.push_back(a.pose);
    rec.frames.push_back(std::move(f));
  };
  record_frame();
  builder.prepare(env.path());
  while (env.outcome() == sim::Outcome::running) {
    env.scan(ranges);
    // Decision time: the state from the scan, then the policy (the planner
    // builds its own state again inside, as it does on a vehicle).
    const auto t0 = std::chrono::steady_clock::now();
    const Observation obs{ranges, env.pose(), env.speed(), &env.path(), env.goal_s(), env.time_s()};
    if (Status s = builder.build(obs, state); !s.ok()) break;  // cannot happen with a matching spec
    if (opts.state_every > 0 && env.steps() % opts.state_every == 0) rec.states.insert(rec.states.end(), state.begin(), state.end());
    const policies::Command cmd = policy.act({ranges, builder, state, env.path(), env.pose(), env.speed(), env.goal_s(), env.time_s()});
    rec.decision_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    rec.commands.push_back(cmd);
    if (opts.record_free_views) rec.free_views.push_back(free_view(builder, cmd.curvature));
    if (opts.fan_every > 0 && env.steps() % opts.fan_every == 0)
      rec.fans.push_back(snapshot(env, builder.spec().tentacles, cmd.tentacle));
    const sim::StepResult r = env.step(cmd.curvature, cmd.speed);
    rec.reward += r.reward;
    rec.trajectory.push_back(env.pose());
    record_frame();
  }
  rec.outcome = env.outcome();
  rec.contact = env.contact();
  rec.steps = env.steps();
  if (opts.fleet) {
    rec.fleet_run = true;
    while (env.step_fleet()) record_frame();
  }
  std::vector<bool> touched(env.other_agvs().size(), false), caused(env.other_agvs().size(), false);
  for (const sim::AgentContact& c : env.agent_contacts()) {
    touched[static_cast<std::size_t>(c.agv)] = true;
    if (c.at_fault) caused[static_cast<std::size_t>(c.agv)] = true;
  }
  for (std::size_t i = 0; i < env.other_agvs().size(); ++i) {
    const sim::OtherAgv& a = env.other_agvs()[i];
    if (!a.driver) continue;
    ++rec.agents_driven;
    rec.agents_arrived += a.arrived;
    rec.agents_with_contact += touched[i];
    rec.agents_at_fault += caused[i];
  }
  return rec;
}

}  // namespace agv::eval
