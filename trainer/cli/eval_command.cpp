// agv eval: a model through the runtime's Planner on a scenario or a seeded
// random suite, reported as text or JSON.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/json_out.hpp"
#include "cli/scenario_arg.hpp"
#include "eval/evaluation.hpp"
#include "viz/scene_png.hpp"

namespace agv::cli {
namespace {

struct EvalArgs {
  std::string model = std::string(AGV_SOURCE_DIR) + "/models/agv_actor.onnx";
  std::string scenario = "random";
  int episodes = 200;
  std::uint64_t seed = 1;
  bool json = false, shield = false, straight = false;
  std::string png;
};

int fail(const Status& s) {
  std::fprintf(stderr, "agv eval: %s\n", s.message().c_str());
  return 2;
}

nlohmann::json summary_json(const eval::EvalSummary& s) {
  return {{"episodes", s.episodes},
          {"success_rate", s.success_rate},
          {"collision_rate", s.collision_rate},
          {"edge_rate", s.edge_rate},
          {"timeout_rate", s.timeout_rate},
          {"mean_max_lateral_m", s.mean_max_lateral},
          {"mean_rms_lateral_m", s.mean_rms_lateral},
          {"mean_min_clearance_m", s.mean_min_clearance},
          {"mean_path_length_m", s.mean_path_length},
          {"mean_steps", s.mean_steps},
          {"mean_reward", s.mean_reward}};
}

int run_eval(const EvalArgs& a) {
  auto model = CompiledModel::load_file(a.model);
  if (!model.ok()) return fail(model.status());
  std::vector<sim::Scenario> scenarios;
  const bool random = a.scenario == "random";
  if (random) {
    sim::RandomScenarioConfig rc;
    if (a.straight) rc.curve_probability = 0.0;
    scenarios = eval::evaluation_scenarios(rc, a.episodes, a.seed);
  } else {
    auto sc = resolve_scenario(a.scenario, a.seed);
    if (!sc.ok()) return fail(sc.status());
    scenarios.push_back(*sc);
  }
  auto summary = eval::evaluate_model(*model, scenarios, a.shield);
  if (!summary.ok()) return fail(summary.status());
  nlohmann::json j = summary_json(*summary);
  j["planner"] = a.shield ? "drl+shield" : "drl";
  if (!random) {
    // One scenario: its episode in full, as `agv sim` prints it, and a picture.
    const sim::EnvConfig cfg;
    auto env = sim::Environment::create(scenarios[0], cfg);
    PlannerConfig pc;
    pc.shield.enabled = a.shield;
    auto planner = Planner::create(*model, pc);
    if (!env.ok() || !planner.ok()) return fail(env.ok() ? planner.status() : env.status());
    const sim::Environment initial = *env;
    eval::PlannerPolicy policy(std::move(planner).value());
    StateBuilder builder(pc.spec);
    const eval::EpisodeRecord rec = eval::run_episode(*env, policy, builder, {a.png.empty() ? 0 : 30});
    const nlohmann::json episode = to_json(rec, false);
    for (const auto& [k, v] : episode.items()) j[k] = v;
    if (!a.png.empty()) {
      const cv::Mat img = viz::render_scene(initial, {{j["planner"].get<std::string>(), rec.trajectory, viz::layer_color(0)}}, rec.fans,
                                            {90.0, scenarios[0].name + "  " + j["planner"].get<std::string>() + "  " +
                                                       sim::to_string(rec.outcome)});
      if (Status s = viz::write_png(a.png, img); !s.ok()) return fail(s);
    }
  }
  if (a.json) {
    std::cout << j.dump() << "\n";
  } else {
    std::printf("%s on %s: %d episodes, success %.1f%%, collision %.1f%%, edge %.1f%%, timeout %.1f%%\n",
                j["planner"].get<std::string>().c_str(), random ? "random scenarios" : a.scenario.c_str(), summary->episodes,
                100 * summary->success_rate, 100 * summary->collision_rate, 100 * summary->edge_rate, 100 * summary->timeout_rate);
    std::printf("max lateral %.3f m, RMS lateral %.3f m, min clearance %.3f m, path %.2f m, %.0f steps (means)\n",
                summary->mean_max_lateral, summary->mean_rms_lateral, summary->mean_min_clearance, summary->mean_path_length,
                summary->mean_steps);
  }
  return 0;
}

}  // namespace

Runner add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* sub = app.add_subcommand("eval", "Evaluate a model through agv::Planner on a scenario or random suite");
  sub->add_option("--model", args->model, "ONNX actor (default: the shipped models/agv_actor.onnx)");
  sub->add_option("--scenario", args->scenario, "Scenario file, shipped name, or 'random'");
  sub->add_option("--episodes", args->episodes, "Episodes for --scenario random")->check(CLI::Range(1, 1000000));
  sub->add_option("--seed", args->seed, "Seed of the random suite (its seeds are never used in training)");
  sub->add_flag("--shield", args->shield, "Turn the safety shield on (off by default: judge the policy itself)");
  sub->add_flag("--straight", args->straight, "Random suite of straight aisles only");
  sub->add_option("--png", args->png, "Picture of the episode (single scenario)");
  sub->add_flag("--json", args->json, "Print one JSON object");
  return [args] { return run_eval(*args); };
}

}  // namespace agv::cli
