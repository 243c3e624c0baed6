#include "learn/collector.hpp"

#include <algorithm>


namespace agv::learn {

Collector::Collector(int envs, std::vector<SceneKind> kinds, const sim::EnvConfig& env_cfg,
                     const ActionDecodeConfig& action, std::uint64_t seed, double shield_share)
    : kinds_(std::move(kinds)), env_cfg_(env_cfg), action_(action), spec_(sim::state_spec_for(env_cfg)),
      builders_(static_cast<std::size_t>(envs), StateBuilder(spec_)), rng_(seed),
      current_(std::make_shared<CurrentActor>(CurrentActor{nullptr, &rng_})),
      shield_share_(shield_share) {
  unshielded_.enabled = false;
  ranges_.resize(spec_.laser.beams);
  next_state_.resize(spec_.size());
  states_.resize(spec_.size(), envs);
  actions_.resize(action_.size(), envs);
  running_.resize(envs);
  for (int i = 0; i < envs; ++i) {
    envs_.push_back(draw_environment());
    shielded_.push_back(draw_shielded());
    observe(static_cast<std::size_t>(i), {states_.col(i).data(), static_cast<std::size_t>(spec_.size())});
  }
}

const SceneKind& Collector::draw_kind() {
  if (kinds_.size() == 1) return kinds_.front();  // no draw: a run without a mixture repeats as before
  return kinds_[pick_scene_kind(kinds_, rng_.uniform())];
}

// A scene of `kind`: an aisle, or a route on one of its maps.
Result<sim::Scenario> Collector::draw_scenario(const SceneKind& kind, std::uint64_t seed) {
  if (kind.maps.empty()) return sim::random_scenario(kind.scenes, seed);
  sim::RandomMapConfig cfg;
  cfg.obstacles_min = std::min(kind.scenes.obstacles_min, 20);
  cfg.obstacles_max = std::min(kind.scenes.obstacles_max, 20);
  cfg.crossing_probability = kind.scenes.crossing_probability;
  return sim::random_map_scenario(kind.maps[seed % kind.maps.size()], cfg, seed);
}

sim::Environment Collector::draw_environment() {
  const SceneKind& kind = draw_kind();
  // Training scenarios use seeds below 2^32; evaluation draws from 2^40 up.
  // Every map gave a scene when the config was read (train_config.cpp).
  for (;;) {
    const std::uint64_t seed = rng_.next() & 0xffffffffULL;
    const Result<sim::Scenario> scenario = draw_scenario(kind, seed);
    if (!scenario.ok()) continue;
    auto env = sim::Environment::create(*scenario, env_cfg_);
    if (env.ok() && attach_training_drivers(*env, *scenario, current_, action_).ok()) return std::move(env).value();
  }
}

// No draw at 0 or 1: runs with the shield always on or off repeat as before.
bool Collector::draw_shielded() {
  if (shield_share_ <= 0.0 || shield_share_ >= 1.0) return shield_share_ >= 1.0;
  return rng_.uniform() < shield_share_;
}

void Collector::reset(std::size_t i) {
  envs_[i] = draw_environment();
  shielded_[i] = draw_shielded();
  builders_[i].reset_history();
  running_[i] = {};
  observe(i, {states_.col(static_cast<Eigen::Index>(i)).data(), static_cast<std::size_t>(spec_.size())});
}

void Collector::observe(std::size_t i, std::span<float> out) {
  sim::Environment& env = envs_[i];
  env.scan(ranges_);
  (void)builders_[i].build({ranges_, env.pose(), env.speed(), &env.path(), env.goal_s(), env.time_s()}, out);
}

void Collector::step(const Actor* actor, double sigma, TransitionSink& replay, std::vector<EpisodeResult>& finished) {
  current_->actor = actor;
  // A = mu(S) + N, clipped to the actor's range [-1, 1] (eq. 5).
  if (actor) {
    (*actor)(states_, actions_);
    for (Eigen::Index k = 0; k < actions_.size(); ++k)
      actions_.data()[k] = std::clamp(actions_.data()[k] + static_cast<float>(sigma * rng_.normal()), -1.0f, 1.0f);
  } else {
    for (Eigen::Index k = 0; k < actions_.size(); ++k) actions_.data()[k] = static_cast<float>(rng_.uniform(-1.0, 1.0));
  }
  for (std::size_t i = 0; i < envs_.size(); ++i) {
    const auto col = static_cast<Eigen::Index>(i);
    const std::span<const float> a(actions_.col(col).data(), static_cast<std::size_t>(action_.size()));
    const Action act = decode_action(a, action_);
    // builders_[i] holds the scan of states_ column i (observe ran on it last).
    const ShieldResult shielded = apply_shield(shielded_[i] ? shield_ : unshielded_, builders_[i], act);
    sim::StepResult r = envs_[i].step(shielded.curvature, shielded.speed);
    if (shielded.intervened) r.reward.shield = -env_cfg_.reward.shield_cost;
    observe(i, next_state_);
    // Only contact ends the return: success and timeout bootstrap, because
    // the AGV drives on along its global path after the local target.
    const bool terminal = r.outcome == sim::Outcome::collision || r.outcome == sim::Outcome::edge;
    const std::span<const float> s(states_.col(col).data(), static_cast<std::size_t>(spec_.size()));
    const double reward = r.reward.total();
    replay.insert({s, a, static_cast<float>(reward), next_state_, terminal});
    running_[i].reward += reward;
    ++running_[i].steps;
    if (r.outcome != sim::Outcome::running) {
      running_[i].outcome = r.outcome;
      finished.push_back(running_[i]);
      reset(i);
    } else {
      std::copy(next_state_.begin(), next_state_.end(), states_.col(col).data());
    }
  }
  current_->actor = nullptr;  // `actor` lives only for this call
}

}  // namespace agv::learn
