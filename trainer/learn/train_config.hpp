#pragma once
// The trainer's hyper-parameters, all in one YAML file (trainer/configs/).
#include <cstdint>
#include <string>

#include "agv/status.hpp"
#include "learn/ddpg.hpp"
#include "sim/environment.hpp"
#include "sim/map_route.hpp"
#include "sim/random_scenario.hpp"
#include "sim/reward.hpp"

namespace agv::learn {

struct NoiseConfig {
  double sigma_start = 0.4, sigma_end = 0.1;
  long decay_steps = 150000;
  double sigma(long step) const {
    const double t = decay_steps > 0 ? std::min(1.0, static_cast<double>(step) / decay_steps) : 1.0;
    return sigma_start + t * (sigma_end - sigma_start);
  }
};

// One kind of training scene and how often it is drawn (env.mixture).
struct SceneKind {
  double weight = 1.0;
  sim::RandomScenarioConfig scenes;
  // env.maps: scenes on these maps instead (sim/map_route.hpp: random routes
  // with obstacles_min..max obstacles and crossing_probability people).
  std::vector<std::shared_ptr<const maps::MapWorld>> maps;
};

// The kind that u in [0, 1) falls on, each kind taking its weight's share.
std::size_t pick_scene_kind(const std::vector<SceneKind>& kinds, double u);

struct TrainConfig {
  std::uint64_t seed = 1;
  int envs_per_worker = 8;
  sim::RandomScenarioConfig scenarios;  // the env keys; with env.mixture, what every kind starts from
  std::vector<std::shared_ptr<const maps::MapWorld>> maps;  // env.maps (files relative to the config)
  std::vector<SceneKind> mixture;       // env.mixture: empty = every scene from `scenarios` (and `maps`)
  sim::RewardConfig reward;
  int state_version = 1;  // env.state_version: 2 adds S_motion (per-sector range rates)
  // env.shield: the ego's actions pass the vehicle's safety shield before the
  // simulator (learn/collector.hpp) and validation drives as drl+shield.
  bool shield = false;
  // env.shield_share (with env.shield): the share of episodes driven through
  // the shield; the rest drive without it, where a contact ends the episode,
  // so that the policy still learns to keep clear by itself.
  double shield_share = 1.0;
  LearnerConfig learner;
  std::size_t buffer_size = 1000000;
  long warmup_steps = 5000;
  int inserts_per_update = 2;
  NoiseConfig noise;
  long export_every = 5000, checkpoint_every = 10000;
  bool checkpoint_replay = false;
  int eval_episodes = 80;
  // run.validation_suites: the random suites the validation episodes are
  // split over (eval::validation_mix); empty: every one of them.
  std::vector<std::string> validation_suites;
  long sync_every = 500;
  std::string source;  // the file it came from, for the model card

  double shielded_share() const { return shield ? shield_share : 0.0; }  // of the collectors' episodes
  std::string describe() const;  // canonical text: checkpoints refuse another config
  sim::EnvConfig env() const;
  std::vector<SceneKind> scene_kinds() const;  // the mixture, or `scenarios` alone    // the simulator as this config trains in it (reward, state version); local and remote workers alike
};

inline constexpr std::uintmax_t kMaxConfigBytes = 1u << 20;

// Errors are one line: "FILE:LINE: key 'learner.gamma': 1.5 is outside [0, 0.9999]".
Result<TrainConfig> load_train_config(const std::string& path);
Result<TrainConfig> parse_train_config(const std::string& yaml_text, const std::string& source = "<string>");

}  // namespace agv::learn
