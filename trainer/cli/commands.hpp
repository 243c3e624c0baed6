#pragma once
// The `agv` command's subcommands. Each registers its options on the app and
// returns a runner. Exit codes (DESIGN.md): 0 success, 1 a check that ran and
// failed, 2 bad input or usage (one line on stderr).
#include <CLI/CLI.hpp>
#include <functional>

namespace agv::cli {

using Runner = std::function<int()>;

Runner add_sim_command(CLI::App& app);
Runner add_bench_command(CLI::App& app);
Runner add_onnx_command(CLI::App& app);
Runner add_train_command(CLI::App& app);
Runner add_eval_command(CLI::App& app);
Runner add_keygen_command(CLI::App& app);
Runner add_push_command(CLI::App& app);
Runner add_vehicle_command(CLI::App& app);
Runner add_fleet_command(CLI::App& app);
Runner add_worker_command(CLI::App& app);
Runner add_figures_command(CLI::App& app);
Runner add_replay_command(CLI::App& app);
Runner add_drive_command(CLI::App& app);
Runner add_curves_command(CLI::App& app);

}  // namespace agv::cli
