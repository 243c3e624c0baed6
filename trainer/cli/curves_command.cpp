// agv curves: validation success against wall time of one or more training
// runs (their metrics.csv), each run's time to a target success and the
// median over the runs: how long training takes to reach a quality.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/errors.hpp"
#include "viz/scene_png.hpp"
#include "viz/validation_curves.hpp"

namespace agv::cli {
namespace {

struct CurvesArgs {
  std::vector<std::string> runs;
  double target = 0.95;
  std::string png;
  bool json = false;
};

int run_curves(const CurvesArgs& a) {
  std::vector<viz::ValidationCurve> curves;
  std::vector<double> reached;
  nlohmann::json runs = nlohmann::json::array();
  for (const std::string& run : a.runs) {
    auto curve = viz::read_validation_curve(run + "/metrics.csv", std::filesystem::path(run).filename().string());
    if (!curve.ok()) return fail("curves", curve.status());
    const std::optional<double> t = viz::time_to_success(*curve, a.target);
    if (t) reached.push_back(*t);
    const double best = curve->success.empty() ? 0.0 : *std::max_element(curve->success.begin(), curve->success.end());
    const double trained = curve->wall_s.empty() ? 0.0 : curve->wall_s.back();
    runs.push_back({{"run", run}, {"seconds_to_target", t ? nlohmann::json(*t) : nlohmann::json(nullptr)},
                    {"best_success", best}, {"seconds", trained}});
    if (!a.json) {
      if (t) std::printf("%s: %.0f %% reached after %.0f s (best %.1f %%)\n", printable(run).c_str(), 100 * a.target, *t, 100 * best);
      else std::printf("%s: %.0f %% not reached in %.0f s (best %.1f %%)\n", printable(run).c_str(), 100 * a.target, trained, 100 * best);
    }
    curves.push_back(std::move(curve).value());
  }
  // The median counts a run that never got there as slower than every one
  // that did: with fewer than half the runs there, there is no median.
  std::optional<double> median;
  std::sort(reached.begin(), reached.end());
  const std::size_t middle = (a.runs.size() - 1) / 2;
  if (middle < reached.size()) median = reached[middle];
  if (a.json) {
    std::printf("%s\n", nlohmann::json{{"target", a.target}, {"runs", runs},
                                       {"median_seconds_to_target", median ? nlohmann::json(*median) : nlohmann::json(nullptr)}}
                            .dump()
                            .c_str());
  } else if (median) {
    std::printf("median time to %.0f %%: %.0f s over %zu runs\n", 100 * a.target, *median, a.runs.size());
  } else {
    std::printf("median time to %.0f %%: not reached by half of the %zu runs\n", 100 * a.target, a.runs.size());
  }
  if (!a.png.empty()) {
    if (Status s = viz::write_png(a.png, viz::draw_validation_curves(curves, a.target)); !s.ok()) return fail("curves", s);
    if (!a.json) std::printf("wrote %s\n", printable(a.png).c_str());
  }
  return 0;
}

}  // namespace

Runner add_curves_command(CLI::App& app) {
  auto args = std::make_shared<CurvesArgs>();
  CLI::App* sub = app.add_subcommand("curves", "Validation success against wall time of training runs, and each run's time to a target");
  sub->add_option("runs", args->runs, "Training run folders (agv train --out)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--target", args->target, "Validation success to time (a fraction)")->check(CLI::Range(0.0, 1.0));
  sub->add_option("--png", args->png, "Draw the curves into this PNG");
  sub->add_flag("--json", args->json, "Print the times as JSON");
  return [args] { return run_curves(*args); };
}

}  // namespace agv::cli
