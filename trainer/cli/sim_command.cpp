// agv sim: one episode of a scripted policy, reported as text or JSON, with an
// optional picture of the run.
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "cli/arg_checks.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"
#include "cli/json_out.hpp"
#include "eval/agent_drivers.hpp"
#include "cli/scenario_arg.hpp"
#include "policies/scripted_policies.hpp"
#include "sim/map_route.hpp"
#include "viz/scene_png.hpp"

namespace agv::cli {
namespace {

struct SimArgs {
  std::string scenario, map;
  std::vector<double> from, to;  // X,Y on --map
  std::string policy = "tentacle-rule";
  std::string png, video;
  std::uint64_t seed = 1;
  bool json = false;
  int fan_every = 30;
};

int fail(const Status& s) { return cli::fail("sim", s); }

// --scenario, or --map with --from and --to (the route planned on the map).
Result<sim::Scenario> sim_scenario(const SimArgs& a) {
  if (a.map.empty()) {
    if (a.scenario.empty()) return Status{StatusCode::invalid_argument, "give --scenario, or --map with --from and --to"};
    return resolve_scenario(a.scenario, a.seed);
  }
  if (!a.scenario.empty()) return Status{StatusCode::invalid_argument, "--map goes without --scenario"};
  if (a.from.empty() || a.to.empty()) return Status{StatusCode::invalid_argument, "--map needs --from X,Y and --to X,Y"};
  auto world = maps::MapWorld::load(a.map);
  if (!world.ok()) return world.status();
  return sim::map_route_scenario(*world, {a.from[0], a.from[1]}, {a.to[0], a.to[1]});
}

int run_sim(const SimArgs& a) {
  auto scenario = sim_scenario(a);
  if (!scenario.ok()) return fail(scenario.status());
  const sim::EnvConfig cfg;
  auto env = sim::Environment::create(*scenario, cfg);
  if (!env.ok()) return fail(Status{env.status().code(), scenario->name + ": " + env.status().message()});
  const StateSpec spec = sim::state_spec_for(cfg);
  const eval::PolicyFactory make_policy = [&]() -> Result<std::unique_ptr<policies::Policy>> {
    if (a.policy == "straight") return policies::make_straight_policy(cfg.speed);
    return policies::make_tentacle_rule_policy(spec, {});
  };
  if (Status s = eval::attach_agent_drivers(*env, *scenario, nullptr, &make_policy); !s.ok()) return fail(s);
  const sim::Environment initial = *env;
  std::unique_ptr<policies::Policy> policy = std::move(make_policy()).value();
  StateBuilder builder(spec);
  const bool moving = !initial.other_agvs().empty() ||
                      std::any_of(initial.obstacles().begin(), initial.obstacles().end(), [](const sim::MovingCircle& m) { return m.motion.moves(); });
  eval::EpisodeOptions opts;
  opts.fan_every = a.png.empty() ? 0 : a.fan_every;
  opts.record_frames = !a.video.empty() || (!a.png.empty() && moving);
  const eval::EpisodeRecord rec = eval::run_episode(*env, *policy, builder, opts);

  const std::string title = scenario->name + "  policy " + policy->name() + "  outcome " + sim::to_string(rec.outcome);
  if (!a.png.empty()) {
    const cv::Mat img = viz::render_scene(initial, {{policy->name(), rec.trajectory, viz::layer_color(0)}}, rec.fans,
                                          {90.0, title}, rec.frames);
    if (Status s = viz::write_png(a.png, img); !s.ok()) return fail(s);
  }
  if (!a.video.empty())
    if (Status s = viz::write_video(a.video, initial, rec, {60.0, title}); !s.ok()) return fail(s);
  if (a.json) {
    std::cout << to_json(rec).dump() << "\n";
  } else {
    std::printf("scenario %s, policy %s: %s after %d steps", scenario->name.c_str(), policy->name().c_str(),
                sim::to_string(rec.outcome), rec.steps);
    if (rec.contact) std::printf(" (%s at x=%.3f y=%.3f)", rec.contact->with.c_str(), rec.contact->at.x, rec.contact->at.y);
    std::printf("\nreward: tangent %.2f  normal %.2f  collision %.2f  zone %.2f  wait %.2f  lateral %.2f  total %.2f\n",
                rec.reward.tangent, rec.reward.normal, rec.reward.collision, rec.reward.zone, rec.reward.wait, rec.reward.lateral,
                rec.reward.total());
    if (!a.png.empty()) std::printf("picture: %s\n", a.png.c_str());
    if (!a.video.empty()) std::printf("video: %s (%zu frames at 10 per second)\n", a.video.c_str(), rec.frames.size());
  }
  return 0;
}

}  // namespace

Runner add_sim_command(CLI::App& app) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* sub = app.add_subcommand("sim", "Run one simulated episode with a scripted policy");
  sub->add_option("--scenario", args->scenario, "Scenario YAML file, shipped scenario name, or 'random'");
  sub->add_option("--map", args->map, "Nav2 map_server YAML: drive the route planned on it --from --to (A*, then smoothed)");
  for (auto [name, out] : {std::pair{"--from", &args->from}, std::pair{"--to", &args->to}})
    sub->add_option(name, *out, std::string("With --map: the route's ") + (name[2] == 'f' ? "start" : "goal") + " X,Y in the map frame [m]")
        ->delimiter(',')
        ->expected(2)
        ->check(CLI::Range(-1e6, 1e6));
  sub->add_option("--policy", args->policy, "straight | tentacle-rule")
      ->check(CLI::IsMember({"straight", "tentacle-rule"}));
  sub->add_option("--png", args->png, "Write a picture of the episode to this PNG file (with every mover's track)");
  sub->add_option("--video", args->video, "Write the episode as a video to this .avi file (MJPG, 10 frames per second)");
  sub->add_option("--seed", args->seed, "Seed for --scenario random")->check(seed_check());
  sub->add_option("--fan-every", args->fan_every, "Draw the tentacle fan every N steps in the PNG")->check(CLI::Range(1, 100000));
  sub->add_flag("--json", args->json, "Print one JSON object: outcome, collision, steps, trajectory, reward");
  return [args] { return run_sim(*args); };
}

}  // namespace agv::cli
