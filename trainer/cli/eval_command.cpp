// agv eval: planners judged as planner users judge them, on a scenario or a
// suite, reported as text (a Markdown table), JSON or CSV, with a picture
// for single-scenario suites.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <nlohmann/json.hpp>

#include "cli/arg_checks.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"
#include "cli/json_out.hpp"
#include "cli/scenario_arg.hpp"
#include "eval/evaluation.hpp"
#include "eval/suites.hpp"
#include "files/atomic_file.hpp"
#include "files/data_dir.hpp"
#include "viz/scene_png.hpp"

namespace agv::cli {
namespace {

struct EvalArgs {
  std::string model = files::data_path("models/agv_actor.onnx");
  std::string scenario, suite, map, planner = "drl", csv, episodes_csv, decisions_csv, png, video;
  int episodes = -1;
  int pick = -1;  // only this scenario of the suite
  int jobs = 1;   // scenarios run at once
  std::uint64_t seed = 1;
  bool json = false, shield = false, straight = false, markdown = false, fleet = false;
};

int fail(const Status& s) { return cli::fail("eval", s); }

double json_number(double v) { return std::isfinite(v) ? v : -1.0; }  // JSON has no NaN: -1 = not applicable
// A CSV field: empty where not applicable (a bearing of -1 degree is a value).
std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream out;
  out << v;
  return out.str();
}

nlohmann::json summary_json(const eval::EvalSummary& s) {
  return {{"episodes", s.episodes},
          {"success_rate", s.success_rate},
          {"collision_rate", s.collision_rate},
          {"static_collision_rate", s.static_collision_rate},
          {"at_fault_collision_rate", s.at_fault_collision_rate},
          {"edge_rate", s.edge_rate},
          {"timeout_rate", s.timeout_rate},
          {"mean_time_to_completion_s", json_number(s.mean_time_s)},
          {"mean_path_length_ratio", json_number(s.mean_path_ratio)},
          {"mean_max_lateral_m", s.mean_max_lateral},
          {"mean_rms_lateral_m", s.mean_rms_lateral},
          {"mean_min_clearance_m", s.mean_min_clearance},
          {"mean_curvature_change", s.mean_curvature_change},
          {"mean_rms_jerk", s.mean_rms_jerk},
          {"mean_return_distance_m", json_number(s.mean_return_distance)},
          {"mean_path_length_m", s.mean_path_length},
          {"mean_steps", s.mean_steps},
          {"mean_reward", s.mean_reward},
          {"decision_p50_us", s.decision_p50_us},
          {"decision_p99_us", s.decision_p99_us},
          {"agents_arrival_rate", json_number(s.agents_arrival_rate)},
          {"agents_contact_rate", json_number(s.agents_contact_rate)},
          {"agents_at_fault_contact_rate", json_number(s.agents_at_fault_contact_rate)},
          {"fleet_arrival_rate", json_number(s.fleet_arrival_rate)}};
}

const char* kColumns[] = {"success_rate", "collision_rate", "static_collision_rate", "at_fault_collision_rate", "edge_rate", "timeout_rate", "mean_time_to_completion_s",
                          "mean_path_length_ratio", "mean_max_lateral_m", "mean_rms_lateral_m", "mean_min_clearance_m",
                          "mean_curvature_change", "mean_rms_jerk", "mean_return_distance_m", "decision_p50_us", "decision_p99_us",
                          "agents_arrival_rate", "agents_contact_rate", "agents_at_fault_contact_rate"};

// A text field of a CSV row, quoted (RFC 4180) when it holds a comma, a quote
// or a line break: a suite may be a map's file name.
std::string csv_text(const std::string& v) {
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string out = "\"";
  for (char c : v) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The other AGVs' planners in scenario order, ';' between them ("" without any).
std::string agv_planners(const sim::Scenario& sc) {
  std::string out;
  for (const sim::AgvSpec& a : sc.agvs) out += (out.empty() ? "" : ";") + a.planner;
  return out;
}

// One row per episode and planner: which scenario failed, how, what stood
// nearest at the end (a timeout's reason) and what drove the other AGVs (a
// tentacle-rule AGV has no recovery: one stuck beside an obstacle stands for
// good), to pick one for --pick --video.
std::string episodes_csv(const std::string& suite, const std::vector<sim::Scenario>& scenarios,
                         const std::vector<std::pair<std::string, std::vector<eval::EpisodeMetrics>>>& per_planner) {
  std::ostringstream csv;
  csv << "suite,planner,episode,scenario,outcome,contact,at_fault,steps,time_s,min_clearance_m,rms_lateral_m,nearest_at_end,gap_at_end_m,"
         "agents_driven,agents_arrived,agents_at_fault,contact_bearing_deg,speed_at_contact_mps,agv_planners\n";
  for (const auto& [planner, episodes] : per_planner)
    for (std::size_t i = 0; i < episodes.size(); ++i) {
      const eval::EpisodeMetrics& e = episodes[i];
      csv << csv_text(suite) << "," << planner << "," << i << "," << csv_text(scenarios[i].name) << "," << sim::to_string(e.outcome) << ","
          << csv_text(e.contact_with) << "," << e.at_fault_collision << "," << e.steps << "," << json_number(e.time_s) << "," << e.min_clearance << ","
          << e.rms_lateral << "," << csv_text(e.nearest_at_end) << "," << json_number(e.gap_at_end) << "," << e.agents_driven << ","
          << e.agents_arrived << "," << e.agents_at_fault << "," << csv_number(e.contact_bearing_deg) << "," << csv_number(e.speed_at_contact)
          << "," << csv_text(agv_planners(scenarios[i])) << "\n";
    }
  return csv.str();
}

// One row per decision of one episode: where the AGV was, what it was told
// and why, and what the scan left free (why a timeout stood).
std::string decisions_csv(const std::string& planner, const eval::EpisodeRecord& rec, double dt) {
  std::ostringstream csv;
  csv << "planner,step,time_s,x,y,theta_rad,speed_mps,curvature_per_m,tentacle,reason,shield_intervened,free_ds_m,best_free_ds_m,"
         "nearest_return_m\n";
  for (std::size_t i = 0; i < rec.commands.size(); ++i) {
    const policies::Command& c = rec.commands[i];
    const Pose2& p = rec.trajectory[i];
    const eval::FreeView& v = rec.free_views[i];
    csv << planner << "," << i << "," << json_number(dt * static_cast<double>(i)) << "," << p.x << "," << p.y << "," << p.theta << ","
        << c.speed << "," << c.curvature << "," << c.tentacle << "," << (*c.reason ? c.reason : "-") << "," << c.shield_intervened << ","
        << v.free_ds << "," << v.best_free_ds << "," << v.nearest << "\n";
  }
  return csv.str();
}

void print_markdown(const std::string& suite, const std::vector<std::pair<std::string, nlohmann::json>>& rows) {
  std::printf("suite %s, %d episodes per planner\n\n", suite.c_str(), rows.empty() ? 0 : rows[0].second["episodes"].get<int>());
  std::printf("| planner | success | collision | of which static | of which at fault | edge | timeout | time s | path ratio | max lat m | RMS lat m | min clear m | sum dk | jerk | return m | p50 us | p99 us | others arrived | others touched | of which they caused |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [name, j] : rows) {
    std::printf("| %s |", name.c_str());
    for (const char* c : kColumns) {
      const double v = j[c].get<double>();
      const bool rate = std::string(c).find("_rate") != std::string::npos;
      if (v < 0) std::printf(" - |");
      else if (rate) std::printf(" %.1f %% |", 100 * v);
      else std::printf(" %.3g |", v);
    }
    std::printf("\n");
  }
  for (const auto& [name, j] : rows)
    if (const double v = j["fleet_arrival_rate"].get<double>(); v >= 0)
      std::printf("\n%s, the fleet's run: %.1f %% of the AGVs (the ego and those driving themselves) reached their targets\n", name.c_str(), 100 * v);
}

int run_eval(const EvalArgs& a) {
  // Scenarios: --suite, else --scenario (a file, a shipped name, or random).
  std::string suite = a.suite;
  std::vector<sim::Scenario> scenarios;
  const int count = a.episodes > 0 ? a.episodes : (a.suite.empty() && a.map.empty() ? 200 : 500);
  if (!a.map.empty()) {
    if (!a.suite.empty() || !a.scenario.empty()) return fail({StatusCode::invalid_argument, "--map goes without --suite and --scenario"});
    auto s = eval::map_suite(a.map, count, a.seed);
    if (!s.ok()) return fail(s.status());
    scenarios = std::move(s).value();
    suite = "map " + a.map;
  } else if (suite.empty() && (a.scenario.empty() || a.scenario == "random")) {
    sim::RandomScenarioConfig rc;
    if (a.straight) rc.curve_probability = 0.0;
    scenarios = eval::evaluation_scenarios(rc, count, a.seed);
    suite = a.straight ? "random-straight" : "random";
  } else if (suite.empty()) {
    auto sc = resolve_scenario(a.scenario, a.seed);
    if (!sc.ok()) return fail(sc.status());
    scenarios.push_back(*sc);
    suite = sc->name;
  } else {
    auto s = eval::make_suite(suite, count, a.seed);
    if (!s.ok()) return fail(s.status());
    scenarios = std::move(s).value();
  }
  if (a.pick >= 0) {
    if (a.pick >= static_cast<int>(scenarios.size()))
      return fail({StatusCode::invalid_argument, "--pick " + std::to_string(a.pick) + ": the suite has " + std::to_string(scenarios.size()) +
                                                     " scenarios (0.." + std::to_string(scenarios.size() - 1) + ")"});
    scenarios = {scenarios[static_cast<std::size_t>(a.pick)]};
    suite += " #" + std::to_string(a.pick);
  }
  std::vector<std::string> planners;
  if (a.planner == "all") planners = eval::planner_names();
  else planners.push_back(a.shield && a.planner == "drl" ? "drl+shield" : a.planner);
  std::shared_ptr<const CompiledModel> model;
  for (const std::string& p : planners)
    if (p.rfind("drl", 0) == 0 && !model) {
      auto m = CompiledModel::load_file(a.model);
      if (!m.ok()) return fail(m.status());
      model = *m;
    }

  const bool single = scenarios.size() == 1;
  if (!a.video.empty() && (!single || planners.size() != 1))
    return fail({StatusCode::invalid_argument, "--video needs one scenario (--scenario, or --suite with --pick) and one planner"});
  if (!a.decisions_csv.empty() && (!single || planners.size() != 1))
    return fail({StatusCode::invalid_argument, "--decisions-csv needs one scenario (--scenario, or --suite with --pick) and one planner"});
  if (!a.png.empty() && !single) return fail({StatusCode::invalid_argument, "--png needs a single-scenario suite"});
  // The one scenario as it starts, drawn under the tracks of --png and --video.
  std::optional<sim::Environment> scene;
  if (!a.video.empty() || !a.png.empty()) {
    auto env = sim::Environment::create(scenarios[0], {});
    if (!env.ok()) return fail(env.status());
    scene.emplace(std::move(env).value());
  }
  std::vector<std::pair<std::string, nlohmann::json>> rows;
  std::vector<std::pair<std::string, std::vector<eval::EpisodeMetrics>>> per_planner;
  std::vector<viz::TrajectoryLayer> layers;
  std::vector<eval::FanSnapshot> fans;
  std::vector<eval::SceneFrame> frames;
  const sim::EnvConfig env_cfg;  // every suite is judged in the default simulator
  for (std::size_t i = 0; i < planners.size(); ++i) {
    auto factory = eval::planner_factory(planners[i], model);
    if (!factory.ok()) return fail(factory.status());
    std::vector<eval::EpisodeRecord> records;
    auto summary = eval::evaluate(*factory, scenarios, env_cfg, single ? &records : nullptr,
                                  {.fan_every = single ? 30 : 0, .record_frames = single && (!a.video.empty() || !a.png.empty()),
                                   .record_free_views = !a.decisions_csv.empty(), .fleet = a.fleet},
                                  a.jobs);
    if (!summary.ok()) return fail(summary.status());
    if (!a.video.empty()) {
      const std::string title = scenarios[0].name + "  planner " + planners[i] + "  outcome " + sim::to_string(records[0].outcome);
      if (Status s = viz::write_video(a.video, *scene, records[0], {60.0, title}); !s.ok()) return fail(s);
    }
    if (!a.decisions_csv.empty())
      if (Status s = files::write_file_atomic(a.decisions_csv, decisions_csv(planners[i], records[0], env_cfg.dt)); !s.ok()) return fail(s);
    per_planner.emplace_back(planners[i], summary->per_episode);
    nlohmann::json j = summary_json(*summary);
    if (single) {
      const nlohmann::json episode = to_json(records[0], false);
      for (const auto& [k, v] : episode.items()) j[k] = v;
      layers.push_back({planners[i], records[0].trajectory, viz::layer_color(static_cast<int>(i))});
      if (fans.empty()) fans = records[0].fans, frames = records[0].frames;  // the movers as the first planner met them
    }
    rows.emplace_back(planners[i], j);
  }

  if (!a.png.empty()) {
    const cv::Mat img = viz::render_scene(*scene, layers, fans, {90.0, scenarios[0].name + "  (tentacle fan: " + planners[0] + ")"}, frames);
    if (Status s = viz::write_png(a.png, img); !s.ok()) return fail(s);
  }
  if (!a.csv.empty()) {
    std::ostringstream csv;
    csv << "suite,planner,episodes";
    for (const char* c : kColumns) csv << "," << c;
    csv << "\n";
    for (const auto& [name, j] : rows) {
      csv << csv_text(suite) << "," << name << "," << j["episodes"].get<int>();
      for (const char* c : kColumns) csv << "," << j[c].get<double>();
      csv << "\n";
    }
    if (Status s = files::write_file_atomic(a.csv, csv.str()); !s.ok()) return fail(s);
  }
  if (!a.episodes_csv.empty())
    if (Status s = files::write_file_atomic(a.episodes_csv, episodes_csv(suite, scenarios, per_planner)); !s.ok()) return fail(s);
  if (a.json) {
    if (rows.size() == 1) {
      nlohmann::json j = rows[0].second;
      j["planner"] = rows[0].first;
      j["suite"] = suite;
      std::cout << j.dump() << "\n";
    } else {
      nlohmann::json j;
      for (const auto& [name, r] : rows) j[name] = r;
      std::cout << j.dump() << "\n";
    }
  } else {
    print_markdown(suite, rows);
  }
  return 0;
}

}  // namespace

Runner add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* sub = app.add_subcommand("eval", "Evaluate planners (the model through agv::Planner, baselines) on a scenario or suite");
  sub->add_option("--model", args->model, "ONNX actor for drl (default: the shipped models/agv_actor.onnx)");
  sub->add_option("--planner", args->planner, "drl | drl+shield | tentacle-rule | apf | all")
      ->check(CLI::IsMember({"drl", "drl+shield", "tentacle-rule", "apf", "all"}));
  sub->add_option("--suite", args->suite, "paper-straight | paper-turn | random-static | random-dynamic | crossing | narrow-passage | density-N | FILE");
  sub->add_option("--scenario", args->scenario, "Scenario file, shipped name, or 'random' (when no --suite)");
  sub->add_option("--map", args->map, "Nav2 map_server YAML: random start/goal pairs on it, with obstacles and people (500 unless --episodes)");
  sub->add_option("--episodes", args->episodes, "Scenarios of a random suite (default 500; 200 for --scenario random)")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--seed", args->seed, "Seed set of the random suites (never used in training; 0 is the trainer's validation set)")->check(seed_check());
  sub->add_flag("--shield", args->shield, "drl with the safety shield (off by default: judge the policy itself)");
  sub->add_flag("--straight", args->straight, "--scenario random: straight aisles only");
  sub->add_flag("--fleet", args->fleet,
                "After the ego's success, run the AGVs that drive themselves on until each has arrived: fleet_arrival_rate "
                "(the ego and the others reaching their targets); arrived AGVs leave the aisle");
  sub->add_option("--png", args->png, "Picture of a single-scenario suite with every planner's trajectory");
  sub->add_option("--csv", args->csv, "Also write the metrics to this CSV file");
  sub->add_option("--episodes-csv", args->episodes_csv, "Also write one row per episode and planner (outcome, contact, what stood nearest at the end)");
  sub->add_option("--decisions-csv", args->decisions_csv,
                  "Also write one row per decision of the one episode (pose, command, reason, the shield, free D_s)");
  sub->add_option("--pick", args->pick, "Only scenario I of the suite (0-based, the episodes CSV's 'episode'): then --png and --video apply")
      ->check(CLI::Range(0, 999999));
  sub->add_option("--video", args->video, "With one scenario and one planner: write the episode as a video (.avi, MJPG, 10 frames per second)");
  sub->add_option("--jobs", args->jobs,
                  "Scenarios run at once on this many threads (default 1): every result equals a serial run's, "
                  "but the decision times then share the cores")
      ->check(CLI::Range(1, 256));
  sub->add_flag("--json", args->json, "Print JSON (one planner: its object; several: an object keyed by planner)");
  return [args] { return run_eval(*args); };
}

}  // namespace agv::cli
