#pragma once
// A worker's environments: steps them in lockstep with the current actor plus
// exploration noise (eq. 5) and inserts every transition into the replay
// buffer. Other AGVs of a scene drive as their planner says, "self" with the
// same actor (learn/self_play.hpp). One collector per worker thread; deterministic given its seed.
//
// With the shield on (env.shield) the ego's action passes the vehicle's safety
// shield (agv/safety_shield.hpp) before the simulator, as it does on a
// vehicle, and the replay keeps the action the policy chose: the shield is
// then part of the environment whose returns the critic learns, so the policy
// is trained for the way it is driven (shielded RL, Alshiekh et al. 2018, the
// shield "post-posed"). Recovery and backing up stay out: they act after
// seconds of standing, which the waiting cost already prices. With a share
// below 1 (env.shield_share) each episode is drawn shielded or not: a policy
// trained only through the shield leans on it and is unsafe without it.
#include <functional>
#include <vector>

#include "agv/action.hpp"
#include "agv/safety_shield.hpp"
#include "agv/state_builder.hpp"
#include "learn/mlp.hpp"
#include "learn/replay_buffer.hpp"
#include "learn/self_play.hpp"
#include "learn/train_config.hpp"
#include "sim/environment.hpp"
#include "sim/random_scenario.hpp"

namespace agv::learn {

struct EpisodeResult {
  double reward = 0.0;
  int steps = 0;
  sim::Outcome outcome = sim::Outcome::running;
};

class Collector {
 public:
  // Each episode's scene is drawn from `kinds` by weight, and driven through
  // the shield with probability `shield_share` (0: never, 1: always).
  Collector(int envs, std::vector<SceneKind> kinds, const sim::EnvConfig& env_cfg,
            const ActionDecodeConfig& action, std::uint64_t seed, double shield_share = 0.0);
  Collector(const Collector&) = delete;  // its self-play AGVs hold its rng
  Collector& operator=(const Collector&) = delete;

  using Actor = learn::Actor;
  // One step of every environment. `actor` null: uniform random actions
  // (warm-up). Finished episodes are appended to `finished`.
  void step(const Actor* actor, double sigma, TransitionSink& sink, std::vector<EpisodeResult>& finished);
  int envs() const { return static_cast<int>(envs_.size()); }
  sim::Rng& rng() { return rng_; }

 private:
  const SceneKind& draw_kind();
  static Result<sim::Scenario> draw_scenario(const SceneKind& kind, std::uint64_t seed);
  sim::Environment draw_environment();
  bool draw_shielded();
  void reset(std::size_t i);
  void observe(std::size_t i, std::span<float> out);

  std::vector<SceneKind> kinds_;
  sim::EnvConfig env_cfg_;
  ActionDecodeConfig action_;
  ShieldConfig shield_, unshielded_;  // the vehicle's defaults, on and off
  StateSpec spec_;
  std::vector<StateBuilder> builders_;  // one per environment: S_motion is each one's own history
  sim::Rng rng_;
  std::shared_ptr<CurrentActor> current_;  // what self-play AGVs act with this step
  double shield_share_;
  std::vector<sim::Environment> envs_;
  std::vector<EpisodeResult> running_;
  std::vector<char> shielded_;  // per environment: this episode drives through the shield
  Matrix states_, actions_;   // S x E, A x E
  std::vector<float> ranges_, next_state_;
};

}  // namespace agv::learn
