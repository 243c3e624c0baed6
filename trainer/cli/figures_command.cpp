// agv figures: the paper's figures, regenerated. Fig. 4 and Fig. 5 (each paper
// scenario with every planner's trajectory and the tentacle fan), Fig. 3 (the
// training reward per episode, from a run's episodes.csv), and success rate
// against obstacle density for every planner.
#include <cstdio>
#include <filesystem>

#include "cli/arg_checks.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"
#include "files/data_dir.hpp"
#include "eval/evaluation.hpp"
#include "eval/suites.hpp"
#include "viz/plot_png.hpp"
#include "viz/scene_png.hpp"
#include "viz/training_reward.hpp"

namespace agv::cli {
namespace {

struct FiguresArgs {
  std::string out = "out", model = files::data_path("models/agv_actor.onnx"), run;
  int episodes = 100;
  std::uint64_t seed = 1;
};

int fail(const Status& s) { return cli::fail("figures", s); }

Status paper_figure(const std::string& suite, const std::string& path, const std::shared_ptr<const CompiledModel>& model) {
  auto scenarios = eval::make_suite(suite, 1, 1);
  if (!scenarios.ok()) return scenarios.status();
  std::vector<viz::TrajectoryLayer> layers;
  std::vector<eval::FanSnapshot> fans;
  const auto names = eval::planner_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto factory = eval::planner_factory(names[i], model);
    if (!factory.ok()) return factory.status();
    std::vector<eval::EpisodeRecord> records;
    auto s = eval::evaluate(*factory, *scenarios, {}, &records, {.fan_every = 35});
    if (!s.ok()) return s.status();
    layers.push_back({names[i] + " (" + sim::to_string(records[0].outcome) + ")", records[0].trajectory, viz::layer_color(static_cast<int>(i))});
    if (i == 0) fans = records[0].fans;
  }
  auto env = sim::Environment::create((*scenarios)[0], {});
  if (!env.ok()) return env.status();
  return viz::write_png(path, viz::render_scene(*env, layers, fans, {90.0, suite + ": all planners, tentacle fan of drl"}));
}

Status reward_figure(const std::string& run_dir, const std::string& path) {
  auto rewards = viz::read_episode_rewards(run_dir + "/episodes.csv");
  if (!rewards.ok()) return rewards.status();
  return viz::write_png(path, viz::draw_training_reward(*rewards));
}

Status density_figure(const std::string& path, const std::shared_ptr<const CompiledModel>& model, int episodes, std::uint64_t seed) {
  std::vector<viz::Series> series;
  const auto names = eval::planner_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto factory = eval::planner_factory(names[i], model);
    if (!factory.ok()) return factory.status();
    viz::Series s{names[i], {}, {}, viz::layer_color(static_cast<int>(i)), 2};
    for (int n = 0; n <= 4; ++n) {
      auto scenarios = eval::make_suite("density-" + std::to_string(n), episodes, seed);
      if (!scenarios.ok()) return scenarios.status();
      auto r = eval::evaluate(*factory, *scenarios);
      if (!r.ok()) return r.status();
      s.x.push_back(n);
      s.y.push_back(100.0 * r->success_rate);
      std::printf("density %d obstacles, %s: success %.1f %%\n", n, names[i].c_str(), 100.0 * r->success_rate);
    }
    series.push_back(std::move(s));
  }
  return viz::write_png(path, viz::plot_lines(series, {"Success rate against obstacle density (straight 12 m aisle, 7 m target)",
                                                       "obstacles", "success %"}));
}

int run_figures(const FiguresArgs& a) {
  auto model = CompiledModel::load_file(a.model);
  if (!model.ok()) return fail(model.status());
  // std::filesystem, never a shell: the folder name is the user's.
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) return fail({StatusCode::io_error, "cannot create '" + a.out + "': " + ec.message()});
  const struct {
    const char* suite;
    const char* file;
  } paper[] = {{"paper-straight", "/fig4_paper_straight.png"}, {"paper-turn", "/fig5_paper_turn.png"}};
  for (const auto& p : paper) {
    if (Status s = paper_figure(p.suite, a.out + p.file, *model); !s.ok()) return fail(s);
    std::printf("wrote %s%s\n", a.out.c_str(), p.file);
  }
  if (!a.run.empty()) {
    if (Status s = reward_figure(a.run, a.out + "/fig3_training_reward.png"); !s.ok()) return fail(s);
    std::printf("wrote %s/fig3_training_reward.png\n", a.out.c_str());
  }
  if (Status s = density_figure(a.out + "/success_vs_density.png", *model, a.episodes, a.seed); !s.ok()) return fail(s);
  std::printf("wrote %s/success_vs_density.png\n", a.out.c_str());
  return 0;
}

}  // namespace

Runner add_figures_command(CLI::App& app) {
  auto args = std::make_shared<FiguresArgs>();
  CLI::App* sub = app.add_subcommand("figures", "Draw the paper's figures (Fig. 3, 4, 5) and success against obstacle density");
  sub->add_option("--out", args->out, "Output folder");
  sub->add_option("--model", args->model, "ONNX actor for drl");
  sub->add_option("--run", args->run, "A training run's folder (for Fig. 3 from its episodes.csv)")->check(CLI::ExistingDirectory);
  sub->add_option("--episodes", args->episodes, "Scenarios per density point and planner")->check(CLI::Range(1, 100000));
  sub->add_option("--seed", args->seed, "Seed set of the density suites")->check(seed_check());
  return [args] { return run_figures(*args); };
}

}  // namespace agv::cli
