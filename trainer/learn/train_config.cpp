#include "learn/train_config.hpp"

#include <yaml-cpp/yaml.h>

#include <sstream>

namespace agv::learn {
namespace {

// Reads key `k` of `node` into `out` when present, with the line on error.
template <typename T>
void read(const YAML::Node& node, const char* k, T& out, const std::string& where) {
  const YAML::Node v = node[k];
  if (!v) return;
  try {
    out = v.as<T>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error("line " + std::to_string(v.Mark().line + 1) + ": key '" + where + k + "' has the wrong type");
  }
}

}  // namespace

std::string TrainConfig::describe() const {
  std::ostringstream o;
  o << "seed=" << seed << ";algo=" << (learner.td3 ? "td3" : "ddpg") << ";envs=" << envs_per_worker << ";actor=";
  for (int h : learner.actor_hidden) o << h << ",";
  o << ";critic=";
  for (int h : learner.critic_hidden) o << h << ",";
  o << ";gamma=" << learner.gamma << ";tau=" << learner.tau << ";lr=" << learner.actor_lr << "," << learner.critic_lr
    << ";batch=" << learner.batch_size << ";buffer=" << buffer_size << ";warmup=" << warmup_steps
    << ";ratio=" << inserts_per_update;
  return o.str();
}

Result<TrainConfig> load_train_config(const std::string& path) {
  TrainConfig c;
  c.source = path;
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap()) return Status{StatusCode::parse_error, path + ": a config is a mapping"};
    read(root, "seed", c.seed, "");
    std::string algo = "td3";
    read(root, "algo", algo, "");
    if (algo != "ddpg" && algo != "td3") return Status{StatusCode::invalid_argument, path + ": key 'algo' must be ddpg or td3"};
    c.learner.td3 = algo == "td3";
    if (const YAML::Node e = root["env"]) {
      read(e, "envs_per_worker", c.envs_per_worker, "env.");
      read(e, "obstacles_min", c.scenarios.obstacles_min, "env.");
      read(e, "obstacles_max", c.scenarios.obstacles_max, "env.");
      read(e, "curve_probability", c.scenarios.curve_probability, "env.");
      read(e, "moving_probability", c.scenarios.moving_probability, "env.");
      read(e, "other_agvs", c.scenarios.other_agvs, "env.");
    }
    if (const YAML::Node l = root["learner"]) {
      read(l, "actor_hidden", c.learner.actor_hidden, "learner.");
      read(l, "critic_hidden", c.learner.critic_hidden, "learner.");
      read(l, "gamma", c.learner.gamma, "learner.");
      read(l, "tau", c.learner.tau, "learner.");
      read(l, "actor_lr", c.learner.actor_lr, "learner.");
      read(l, "critic_lr", c.learner.critic_lr, "learner.");
      read(l, "batch_size", c.learner.batch_size, "learner.");
      read(l, "buffer_size", c.buffer_size, "learner.");
      read(l, "warmup_steps", c.warmup_steps, "learner.");
      read(l, "inserts_per_update", c.inserts_per_update, "learner.");
      read(l, "policy_delay", c.learner.policy_delay, "learner.");
      read(l, "target_noise", c.learner.target_noise, "learner.");
      read(l, "target_noise_clip", c.learner.target_noise_clip, "learner.");
    }
    if (const YAML::Node n = root["noise"]) {
      read(n, "sigma_start", c.noise.sigma_start, "noise.");
      read(n, "sigma_end", c.noise.sigma_end, "noise.");
      read(n, "decay_steps", c.noise.decay_steps, "noise.");
    }
    if (const YAML::Node r = root["run"]) {
      read(r, "export_every", c.export_every, "run.");
      read(r, "checkpoint_every", c.checkpoint_every, "run.");
      read(r, "checkpoint_replay", c.checkpoint_replay, "run.");
      read(r, "eval_episodes", c.eval_episodes, "run.");
      read(r, "sync_every", c.sync_every, "run.");
    }
  } catch (const YAML::BadFile&) {
    return Status{StatusCode::io_error, "cannot read config '" + path + "'"};
  } catch (const YAML::Exception& e) {
    return Status{StatusCode::parse_error, path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg};
  } catch (const std::runtime_error& e) {
    return Status{StatusCode::parse_error, path + ": " + e.what()};
  }
  const LearnerConfig& l = c.learner;
  if (c.envs_per_worker < 1 || c.envs_per_worker > 1024 || l.batch_size < 1 || c.buffer_size < static_cast<std::size_t>(l.batch_size) ||
      c.inserts_per_update < 1 || !(l.gamma >= 0 && l.gamma < 1) || !(l.tau > 0 && l.tau <= 1) || !(l.actor_lr > 0) ||
      !(l.critic_lr > 0) || l.actor_hidden.empty() || l.critic_hidden.empty() || c.export_every < 1 || c.checkpoint_every < 1 ||
      l.policy_delay < 1 || c.eval_episodes < 0 || c.sync_every < 1)
    return Status{StatusCode::invalid_argument, path + ": a value is out of range (see trainer/configs/default.yaml for the rules)"};
  if (Status s = c.scenarios.validate(); !s.ok()) return Status{s.code(), path + ": env: " + s.message()};
  return c;
}

}  // namespace agv::learn
