#include "learn/train_config.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

#include "agv/state_spec.hpp"
#include "config/yaml_section.hpp"
#include "files/small_file.hpp"

namespace agv::learn {

namespace {

// The scene keys of every kind (kSceneKeys below), maps by their size and
// wall count: what a checkpoint's run trained on.
std::string describe_scenes(const std::vector<SceneKind>& kinds) {
  std::ostringstream o;
  for (const SceneKind& k : kinds) {
    const sim::RandomScenarioConfig& c = k.scenes;
    o << "{w=" << k.weight << ",obstacles=" << c.obstacles_min << "-" << c.obstacles_max << ",curve=" << c.curve_probability
      << ",moving=" << c.moving_probability << ",agvs=" << c.other_agvs << ",planners=";
    for (const std::string& p : c.other_agv_planners) o << p << "+";
    o << ",same_way=" << c.same_way_probability << ",crossing=" << c.crossing_probability << ",cart=" << c.cart_probability;
    if (c.min_gap != sim::RandomScenarioConfig{}.min_gap) o << ",gap=" << c.min_gap;  // (added later: earlier runs resume)
    o << ",maps=";
    for (const auto& m : k.maps) o << m->map().width() << "x" << m->map().height() << "@" << m->map().resolution() << "/" << m->walls().size() << "+";
    o << "}";
  }
  return o.str();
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
    << ";ratio=" << inserts_per_update << ";reward=" << reward.w_tangent << "," << reward.w_normal << "," << reward.collision << ","
    << reward.w_zone << "," << reward.stop_cost << ";state=v" << state_version;
  if (shield) o << ";shield=" << reward.shield_cost;  // only when on, so that earlier checkpoints resume
  if (shield && shield_share < 1.0) o << ",share=" << shield_share;
  if (reward.lateral_cost != 0.0) o << ";lateral=" << reward.lateral_cost;  // likewise
  if (learner.products != Products::fp32) o << ";products=" << (learner.products == Products::bf16 ? "bf16" : "bf16-backward");  // likewise
  // The scenes and the validation only when they differ from the defaults,
  // so that checkpoints of default runs written before these keys resume.
  if (const std::string scenes = describe_scenes(scene_kinds()); scenes != describe_scenes(TrainConfig{}.scene_kinds()))
    o << ";scenes=" << scenes;
  if (!validation_suites.empty()) {
    o << ";validation=";
    for (const std::string& s : validation_suites) o << s << ",";
  }
  return o.str();
}

sim::EnvConfig TrainConfig::env() const {
  sim::EnvConfig e;
  e.reward = reward;
  e.state_version = state_version;
  return e;
}

Result<TrainConfig> load_train_config(const std::string& path) {
  auto text = files::read_small_file(path, kMaxConfigBytes);
  if (!text.ok()) return Status{text.status().code(), "config: " + text.status().message()};
  return parse_train_config(*text, path);
}

namespace {

// The keys of one kind of random scene, at env and in each env.mixture entry.
const std::vector<const char*> kSceneKeys{"obstacles_min",        "obstacles_max", "curve_probability",    "moving_probability",
                                          "other_agvs",           "other_agv_planners", "same_way_probability", "crossing_probability",
                                          "cart_probability", "min_gap", "maps"};

// env.maps: map_server YAML files, relative to the config file. Each must
// give a scene here, so that a map with no route fails now, not as a worker
// that keeps drawing.
std::vector<std::shared_ptr<const maps::MapWorld>> read_maps(const config::Section& e, const std::string& path,
                                                             std::vector<std::shared_ptr<const maps::MapWorld>> fallback) {
  const YAML::Node list = e.child("maps");
  if (!list) return fallback;
  if (!list.IsSequence() || list.size() > 16) e.fail(list, e.name("maps"), "expected a list of at most 16 map_server YAML files");
  std::vector<std::shared_ptr<const maps::MapWorld>> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = e.name("maps") + "[" + std::to_string(i) + "]";
    if (!list[i].IsScalar() || list[i].Scalar().empty()) e.fail(list[i], key, "expected a file name");
    const std::filesystem::path file = std::filesystem::path(path).parent_path() / list[i].Scalar();
    auto world = maps::MapWorld::load(std::filesystem::path(list[i].Scalar()).is_absolute() ? list[i].Scalar() : file.string());
    if (!world.ok()) e.fail(list[i], key, world.status().message());
    if (auto sc = sim::random_map_scenario(*world, {}, 0); !sc.ok()) e.fail(list[i], key, sc.status().message());
    out.push_back(*world);
  }
  return out;
}

void read_scene_keys(const config::Section& e, sim::RandomScenarioConfig& sc) {
  e.integer("obstacles_min", sc.obstacles_min, 0, 32);
  e.integer("obstacles_max", sc.obstacles_max, 0, 32);
  e.number("curve_probability", sc.curve_probability, 0.0, 1.0);
  e.number("moving_probability", sc.moving_probability, 0.0, 1.0);
  e.integer("other_agvs", sc.other_agvs, 0, 8);
  e.texts("other_agv_planners", sc.other_agv_planners, 8, {"blind", "tentacle-rule", "self"});
  e.number("same_way_probability", sc.same_way_probability, 0.0, 1.0);
  e.number("crossing_probability", sc.crossing_probability, 0.0, 1.0);
  e.number("cart_probability", sc.cart_probability, 0.0, 1.0);
  e.number("min_gap", sc.min_gap, 0.01, 10.0);  // RandomScenarioConfig::validate then asks for room beside the obstacle
  if (sc.obstacles_max < sc.obstacles_min) e.fail(e.child("obstacles_max"), e.name("obstacles_max"), "is below " + e.name("obstacles_min"));
}

// env.mixture: a list of scene kinds, each `weight` plus the scene keys that
// differ from env's own.
std::vector<SceneKind> read_mixture(const config::Section& e, const sim::RandomScenarioConfig& base,
                                    const std::vector<std::shared_ptr<const maps::MapWorld>>& base_maps, const std::string& path) {
  const YAML::Node list = e.child("mixture");
  constexpr std::size_t kMaxKinds = 16;
  if (!list.IsSequence() || list.size() < 1 || list.size() > kMaxKinds)
    e.fail(list, "env.mixture", "expected a list of 1 to " + std::to_string(kMaxKinds) + " scene kinds");
  std::vector<const char*> keys = kSceneKeys;
  keys.push_back("weight");
  std::vector<SceneKind> kinds;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const config::Section k(list[i], "env.mixture[" + std::to_string(i) + "]", path, keys);
    SceneKind kind{1.0, base, base_maps};
    k.number("weight", kind.weight, 1e-6, 1e6);
    read_scene_keys(k, kind.scenes);
    kind.maps = read_maps(k, path, base_maps);
    kinds.push_back(std::move(kind));
  }
  return kinds;
}

}  // namespace

std::size_t pick_scene_kind(const std::vector<SceneKind>& kinds, double u) {
  double total = 0.0;
  for (const SceneKind& k : kinds) total += k.weight;
  double x = u * total;
  for (std::size_t i = 0; i + 1 < kinds.size(); ++i) {
    if (x < kinds[i].weight) return i;
    x -= kinds[i].weight;
  }
  return kinds.size() - 1;
}

std::vector<SceneKind> TrainConfig::scene_kinds() const {
  return mixture.empty() ? std::vector<SceneKind>{{1.0, scenarios, maps}} : mixture;
}

// Every key, its bounds and its meaning: trainer/configs/default.yaml.
Result<TrainConfig> parse_train_config(const std::string& yaml_text, const std::string& path) {
  TrainConfig c;
  c.source = path;
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    const config::Section top(root, "", path, {"seed", "algo", "env", "reward", "learner", "noise", "run"});
    top.seed("seed", c.seed);
    std::string algo = "td3";
    top.text("algo", algo, {"ddpg", "td3"});
    c.learner.td3 = algo == "td3";
    if (top.has("env")) {
      std::vector<const char*> keys = kSceneKeys;
      keys.insert(keys.end(), {"envs_per_worker", "state_version", "shield", "shield_share", "mixture"});
      const config::Section e(top.child("env"), "env", path, keys);
      e.integer("envs_per_worker", c.envs_per_worker, 1, 1024);
      e.integer("state_version", c.state_version, 1, agv::StateSpec::kLatestVersion);
      e.boolean("shield", c.shield);
      e.number("shield_share", c.shield_share, 0.0, 1.0);
      if (c.shield_share < 1.0 && !c.shield)
        e.fail(e.child("shield_share"), "env.shield_share", "is the share of episodes driven through the shield and needs env.shield: true");
      read_scene_keys(e, c.scenarios);
      c.maps = read_maps(e, path, {});
      if (e.has("mixture")) c.mixture = read_mixture(e, c.scenarios, c.maps, path);
    }
    if (top.has("reward")) {
      const config::Section r(top.child("reward"), "reward", path, {"tangent", "normal", "collision", "zone", "stop_cost", "shield_cost", "lateral_cost"});
      r.number("tangent", c.reward.w_tangent, 0.0, 100.0);
      r.number("normal", c.reward.w_normal, 0.0, 100.0);
      r.number("collision", c.reward.collision, -10000.0, 0.0);
      r.number("zone", c.reward.w_zone, 0.0, 100.0);
      r.number("stop_cost", c.reward.stop_cost, 0.0, 100.0);
      r.number("shield_cost", c.reward.shield_cost, 0.0, 100.0);
      r.number("lateral_cost", c.reward.lateral_cost, 0.0, 100.0);
      if (c.reward.shield_cost > 0.0 && !c.shield)
        r.fail(r.child("shield_cost"), "reward.shield_cost", "prices the shield's interventions and needs env.shield: true");
    }
    if (top.has("learner")) {
      const config::Section l(top.child("learner"), "learner", path,
                              {"actor_hidden", "critic_hidden", "gamma", "tau", "actor_lr", "critic_lr", "batch_size", "buffer_size",
                               "warmup_steps", "inserts_per_update", "policy_delay", "target_noise", "target_noise_clip", "products"});
      l.sizes("actor_hidden", c.learner.actor_hidden, 8, 1, 4096);
      l.sizes("critic_hidden", c.learner.critic_hidden, 8, 1, 4096);
      l.number("gamma", c.learner.gamma, 0.0, 0.9999);
      l.number("tau", c.learner.tau, 1e-6, 1.0);
      l.number("actor_lr", c.learner.actor_lr, 1e-8, 1.0);
      l.number("critic_lr", c.learner.critic_lr, 1e-8, 1.0);
      l.integer("batch_size", c.learner.batch_size, 1, 65536);
      l.integer("buffer_size", c.buffer_size, 1, 100000000);
      l.integer("warmup_steps", c.warmup_steps, 0, 10000000);
      l.integer("inserts_per_update", c.inserts_per_update, 1, 1000);
      l.integer("policy_delay", c.learner.policy_delay, 1, 100);
      l.number("target_noise", c.learner.target_noise, 0.0, 10.0);
      l.number("target_noise_clip", c.learner.target_noise_clip, 0.0, 10.0);
      std::string products = "fp32";
      l.text("products", products, {"fp32", "bf16", "bf16-backward"});
      c.learner.products = products == "bf16" ? Products::bf16 : products == "bf16-backward" ? Products::bf16_backward : Products::fp32;
      if (c.buffer_size < static_cast<std::size_t>(c.learner.batch_size))
        l.fail(l.child("buffer_size"), "learner.buffer_size", "is below learner.batch_size (" + std::to_string(c.learner.batch_size) + ")");
    }
    if (top.has("noise")) {
      const config::Section n(top.child("noise"), "noise", path, {"sigma_start", "sigma_end", "decay_steps"});
      n.number("sigma_start", c.noise.sigma_start, 0.0, 10.0);
      n.number("sigma_end", c.noise.sigma_end, 0.0, 10.0);
      n.integer("decay_steps", c.noise.decay_steps, 0, 1000000000);
    }
    if (top.has("run")) {
      const config::Section r(top.child("run"), "run", path,
                              {"export_every", "checkpoint_every", "checkpoint_replay", "eval_episodes", "validation_suites", "sync_every"});
      r.integer("export_every", c.export_every, 1, 1000000000);
      r.integer("checkpoint_every", c.checkpoint_every, 1, 1000000000);
      r.boolean("checkpoint_replay", c.checkpoint_replay);
      r.integer("eval_episodes", c.eval_episodes, 0, 100000);
      r.texts("validation_suites", c.validation_suites, 5, {"random-static", "random-dynamic", "multi-agv", "crossing", "narrow-passage"});
      r.integer("sync_every", c.sync_every, 1, 1000000000);
    }
  } catch (const YAML::Exception& e) {
    return Status{StatusCode::parse_error, path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg};
  } catch (const config::ConfigError& e) {
    return Status{StatusCode::invalid_argument, e.what()};
  }
  if (Status s = c.scenarios.validate(); !s.ok()) return Status{s.code(), path + ": env: " + s.message()};
  for (std::size_t i = 0; i < c.mixture.size(); ++i)
    if (Status s = c.mixture[i].scenes.validate(); !s.ok())
      return Status{s.code(), path + ": env.mixture[" + std::to_string(i) + "]: " + s.message()};
  return c;
}

}  // namespace agv::learn
