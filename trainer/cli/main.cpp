// agv: the trainer-side front door. `agv SUBCOMMAND --help` for each.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <map>

#include "cli/commands.hpp"
#include "cli/errors.hpp"

int main(int argc, char** argv) {
  CLI::App app{"agv-tentacle: DRL tentacle obstacle avoidance for AGVs (simulator, trainer, tools)"};
  app.require_subcommand(1);
  std::map<CLI::App*, agv::cli::Runner> runners;
  auto add = [&](agv::cli::Runner (*make)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    agv::cli::Runner r = make(app);
    runners[app.get_subcommands({}).at(before)] = std::move(r);
  };
  add(agv::cli::add_sim_command);
  add(agv::cli::add_bench_command);
  add(agv::cli::add_onnx_command);
  add(agv::cli::add_train_command);
  add(agv::cli::add_eval_command);
  add(agv::cli::add_keygen_command);
  add(agv::cli::add_push_command);
  add(agv::cli::add_vehicle_command);
  add(agv::cli::add_fleet_command);
  add(agv::cli::add_worker_command);
  add(agv::cli::add_figures_command);
  add(agv::cli::add_curves_command);
  add(agv::cli::add_replay_command);
  add(agv::cli::add_drive_command);
  // An unknown subcommand says so, with the list (CLI11 would only say that
  // one is required).
  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known += (known.empty() ? "" : ", ") + sub->get_name();
      found = found || sub->check_name(argv[1]);
    }
    if (!found) return agv::cli::fail("", "unknown subcommand '" + std::string(argv[1]) + "' (known: " + known + ")");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return agv::cli::fail("", e.what());
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const std::exception& e) {
    return agv::cli::fail("", e.what());
  }
  return 2;
}
