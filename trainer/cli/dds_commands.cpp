// The DDS front door: agv keygen, agv push, agv vehicle.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "agv/dds/hot_swap_vehicle.hpp"
#include "agv/dds/policy_publisher.hpp"
#include "agv/dds/policy_subscriber.hpp"
#include "agv/dds/topics.hpp"
#include "agv/dds/vehicle_status_reader.hpp"
#include "agv/model_contract.hpp"
#include "agv/model_self_test.hpp"
#include "cli/arg_checks.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"
#include "cli/policy_events.hpp"
#include "files/data_dir.hpp"
#include "cli/scenario_arg.hpp"
#include "eval/evaluation.hpp"
#include "sim/random_scenario.hpp"

namespace agv::cli {
namespace {

Result<std::string> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status{StatusCode::io_error, "cannot open '" + path + "'"};
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// --- keygen -------------------------------------------------------------------

struct KeygenArgs {
  std::string out;
};

int run_keygen(const KeygenArgs& a) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // --out names the key pair's base name: OUT.key and OUT.pub.
  if (a.out.empty() || a.out.back() == '/' || fs::is_directory(a.out, ec))
    return fail("keygen", {StatusCode::invalid_argument, "--out '" + a.out + "' is a folder; give a base name such as DIR/trainer"});
  for (const char* ext : {".key", ".pub"})
    if (fs::exists(a.out + ext, ec))
      return fail("keygen", {StatusCode::invalid_argument, "'" + a.out + ext + "' exists; a key is never overwritten (remove it first)"});
  auto key = dds::Ed25519Key::generate();
  if (!key.ok()) return fail("keygen", key.status());
  std::string private_path = a.out, public_path = a.out;
  private_path += ".key";
  public_path += ".pub";
  if (Status s = key->save(private_path, public_path); !s.ok()) return fail("keygen", s);
  std::printf("wrote %s.key (private, keep it on the trainer) and %s.pub (give it to vehicles); key id %s\n", a.out.c_str(),
              a.out.c_str(), key->key_id().c_str());
  return 0;
}

// --- push ---------------------------------------------------------------------

struct PushArgs {
  std::string model, key, model_id = "agv_actor", version;
  int domain = 0, min_vehicles = 1;
  double wait = 5.0;
};

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

int run_push(const PushArgs& a) {
  auto bytes = read_file(a.model);
  if (!bytes.ok()) return fail("push", bytes.status());
  auto model = CompiledModel::load_bytes(dds::as_bytes(*bytes));
  if (!model.ok()) return fail("push", Status{model.status().code(), a.model + ": " + model.status().message()});
  const auto& meta = (*model)->metadata();
  // The version is the model's own agv.model_version, in [1, 2^53 - 1];
  // --version, when given, must agree with it (vehicles refuse a header that
  // differs from its model): renumbering a model is `agv onnx stamp --version`.
  auto declared = model_version_of(**model);
  if (!declared.ok()) return fail("push", Status{declared.status().code(), a.model + ": " + declared.status().message()});
  if (*declared == 0)
    return fail("push", {StatusCode::invalid_argument, a.model + " has no " + std::string(metadata_keys::model_version) +
                                                           "; give it one with agv onnx stamp --version N"});
  const std::uint64_t version = *declared;
  if (!a.version.empty()) {
    auto given = parse_model_version(a.version);
    if (!given.ok()) return fail("push", Status{given.status().code(), "--version: " + given.status().message()});
    if (*given != version)
      return fail("push", {StatusCode::mismatch, "--version " + a.version + " differs from the model's " + metadata_keys::model_version +
                                                     " " + std::to_string(version) + "; renumber it with agv onnx stamp --version " + a.version});
  }
  // The self-test a vehicle runs, here first: a broken model is not published.
  if (auto t = run_model_self_test(*model); !t.ok())
    return fail("push", Status{t.error().code(), a.model + " fails its self-test (" + to_string(t.error().fault) + "), not published: " +
                                                     t.error().message()});
  // The header claims the spec the model itself declares; vehicles compare it with theirs.
  const auto spec_hash = meta.find(metadata_keys::state_spec_hash);
  if (spec_hash == meta.end())
    return fail("push", {StatusCode::invalid_argument, a.model + " has no " + std::string(metadata_keys::state_spec_hash) + " (not an agv actor)"});
  auto key = dds::Ed25519Key::load_private_pem(a.key);
  if (!key.ok()) return fail("push", key.status());
  auto pub = dds::PolicyPublisher::create(a.domain);
  if (!pub.ok()) return fail("push", pub.status());
  auto statuses = dds::VehicleStatusReader::open(a.domain);
  if (!statuses.ok()) return fail("push", statuses.status());
  // Give vehicles a moment to match; late joiners get it anyway (transient-local)
  // for as long as this writer lives, which is why we linger before exiting.
  pub->wait_for_readers(std::max(1, a.min_vehicles), a.wait);
  std::set<std::string> already;  // running this version before it was published (a replay is refused, but they have it)
  for (const auto& [id, s] : statuses->poll())
    if (s.model_version == version) already.insert(id);
  auto msg = dds::sign_policy(a.model_id, static_cast<std::uint64_t>(version), dds::as_bytes(*bytes), *key, spec_hash->second);
  if (!msg.ok()) return fail("push", msg.status());
  if (Status s = pub->publish_raw(*msg); !s.ok()) return fail("push", s);
  // Delivered means taken: a vehicle reports the version in use on agv/vehicle.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.wait);
  std::set<std::string> took, refused;
  std::string reasons;
  for (;;) {
    took.clear(), refused.clear(), reasons.clear();
    for (const auto& [id, s] : statuses->poll()) {
      if (s.model_version == version) took.insert(id);
      else if (s.last_event_version == version && (s.last_event == "model_rejected" || s.last_event == "model_refused"))
        refused.insert(id), reasons += " " + id + ":" + s.last_reason;
    }
    if (static_cast<int>(took.size()) >= a.min_vehicles || std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (static_cast<int>(took.size()) < a.min_vehicles)
    return fail("push", std::to_string(took.size()) + " of at least " + std::to_string(a.min_vehicles) + " vehicle(s) took " + a.model_id +
                            " version " + std::to_string(version) + " within " + seconds_text(a.wait) + " s" +
                            (reasons.empty() ? "" : "; refused by" + reasons),
                1);
  std::this_thread::sleep_until(deadline);  // late joiners still get it while this writer lives
  std::size_t fresh = 0;
  for (const std::string& id : took) fresh += !already.count(id);
  std::printf("published %s version %llu (%zu bytes) on domain %d, signed by key %s; taken by %zu vehicle(s)%s\n", a.model_id.c_str(),
              static_cast<unsigned long long>(version), bytes->size(), a.domain, key->key_id().c_str(), fresh,
              already.empty() ? "" : (", already running it: " + std::to_string(already.size())).c_str());
  return 0;
}

// --- vehicle ------------------------------------------------------------------

struct VehicleArgs {
  std::string scenario = "random", model = files::data_path("models/agv_actor.onnx"), vehicle_id = "vehicle-1";
  std::vector<std::string> trust;
  int domain = 0;
  double seconds = 30.0;
  bool realtime = false, json = false, shield = true;
  std::uint64_t seed = 1;
  int shadow_decisions = dds::ShadowConfig{}.decisions, probation_decisions = dds::ProbationConfig{}.decisions;
};

std::atomic<bool> g_vehicle_stop{false};
extern "C" void vehicle_stop(int) { g_vehicle_stop.store(true); }

struct Printer {
  std::mutex mu;
  bool json;
  void event(const nlohmann::json& j) {
    std::lock_guard<std::mutex> lock(mu);
    if (json) std::cout << j.dump() << std::endl;
    else std::cout << j["event"].get<std::string>() << " " << j.dump() << std::endl;
  }
};

int run_vehicle(const VehicleArgs& a) {
  PlannerConfig pc;
  pc.shield.enabled = a.shield;
  auto model = CompiledModel::load_file(a.model);
  if (!model.ok()) return fail("vehicle", model.status());
  auto initial_version = model_version_of(**model);
  if (!initial_version.ok()) return fail("vehicle", Status{initial_version.status().code(), a.model + ": " + initial_version.status().message()});
  dds::SubscriberConfig sc;
  sc.domain = a.domain;
  sc.vehicle_id = a.vehicle_id;
  auto trusted = dds::load_public_keys(a.trust);
  if (!trusted.ok()) return fail("vehicle", trusted.status());
  sc.verifier.trusted.assign(trusted->begin(), trusted->end());
  Printer out{{}, a.json};
  auto vehicle = dds::HotSwapVehicle::start(*model, pc, sc, {.shadow = {.decisions = a.shadow_decisions}, .probation = {.decisions = a.probation_decisions}},
                                            [&](const dds::PolicyEvent& e) { out.event(policy_event_json(e)); });
  if (!vehicle.ok()) return fail("vehicle", vehicle.status());
  dds::ModelSlot& slot = (*vehicle)->slot();
  dds::ModelRollout& rollout = (*vehicle)->rollout();
  out.event({{"event", "started"}, {"vehicle_id", a.vehicle_id}, {"model_version", *initial_version}, {"domain", a.domain},
             {"trusted_keys", a.trust.size()}});

  std::signal(SIGINT, vehicle_stop);
  std::signal(SIGTERM, vehicle_stop);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const sim::EnvConfig env_cfg;
  std::vector<float> scan(pc.spec.laser.beams);
  std::vector<double> latencies;
  latencies.reserve(1 << 16);
  std::uint64_t episode = 0;
  while (!g_vehicle_stop.load() && elapsed() < a.seconds) {
    auto sc_or = resolve_scenario(a.scenario, a.seed + episode);
    if (!sc_or.ok()) return fail("vehicle", sc_or.status());
    auto env = sim::Environment::create(*sc_or, env_cfg);
    if (!env.ok()) return fail("vehicle", env.status());
    std::set<std::uint64_t> versions_used;
    latencies.clear();
    auto next_tick = std::chrono::steady_clock::now();
    while (env->outcome() == sim::Outcome::running && !g_vehicle_stop.load() && elapsed() < a.seconds) {
      env->scan(scan);
      dds::SlotEntry* e = slot.acquire();  // one model for the whole decision
      const Decision d = e->planner.decide(scan, env->pose(), env->path(), env->speed(), env->goal_s(), env->time_s());
      versions_used.insert(e->model_version);
      latencies.push_back(d.timings.total_us);
      const sim::StepResult r = env->step(d.curvature, d.speed);
      rollout.observe(d, e->planner.last_state(), r.outcome == sim::Outcome::collision || r.outcome == sim::Outcome::edge);
      if (a.realtime) {
        next_tick += std::chrono::milliseconds(100);
        std::this_thread::sleep_until(next_tick);
      }
    }
    std::sort(latencies.begin(), latencies.end());
    auto pct = [&](double p) { return latencies.empty() ? 0.0 : latencies[static_cast<std::size_t>(p * (latencies.size() - 1))]; };
    nlohmann::json j = {{"event", "episode"}, {"scenario", sc_or->name}, {"outcome", sim::to_string(env->outcome())},
                        {"steps", env->steps()}, {"model_versions", std::vector<std::uint64_t>(versions_used.begin(), versions_used.end())},
                        {"decision_p50_us", pct(0.5)}, {"decision_p99_us", pct(0.99)}};
    if (env->contact()) j["collision"] = {{"with", env->contact()->with}, {"x", env->contact()->at.x}, {"y", env->contact()->at.y}};
    out.event(j);
    ++episode;
    if (!a.realtime && a.scenario != "random") std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  out.event({{"event", "stopped"}, {"model_version", slot.model_version()}, {"accepted", (*vehicle)->subscriber().accepted()},
             {"rejected", (*vehicle)->subscriber().rejected()}, {"promoted", rollout.promoted()}, {"refused", rollout.refused()},
             {"rolled_back", rollout.rolled_back()}, {"episodes", episode}});
  return 0;
}

}  // namespace

Runner add_keygen_command(CLI::App& app) {
  auto args = std::make_shared<KeygenArgs>();
  CLI::App* sub = app.add_subcommand("keygen", "Make an Ed25519 key pair for signing policy updates");
  sub->add_option("--out", args->out, "Writes OUT.key (private) and OUT.pub (public)")->required();
  return [args] { return run_keygen(*args); };
}

Runner add_push_command(CLI::App& app) {
  auto args = std::make_shared<PushArgs>();
  CLI::App* sub = app.add_subcommand("push", "Publish an ONNX actor to vehicles over DDS, signed");
  sub->add_option("model", args->model, "ONNX actor")->required()->check(CLI::ExistingFile);
  sub->add_option("--key", args->key, "Private key (agv keygen)")->required()->check(CLI::ExistingFile);
  sub->add_option("--version", args->version, "Expected model version: must equal the model's agv.model_version (a check, not a renumbering)");
  sub->add_option("--model-id", args->model_id, "Model line (the DDS instance key)");
  sub->add_option("--domain", args->domain, "DDS domain id (CYCLONEDDS_URI is honoured)")->check(CLI::Range(0, 230));
  sub->add_option("--wait", args->wait, "Seconds to wait for vehicles to take it, and to linger after writing")
      ->check(CLI::Range(0.0, 3600.0));
  sub->add_option("--min-vehicles", args->min_vehicles, "Exit 1 unless at least this many vehicles took the update within --wait")
      ->check(CLI::Range(0, 100000));
  return [args] { return run_push(*args); };
}

Runner add_vehicle_command(CLI::App& app) {
  auto args = std::make_shared<VehicleArgs>();
  CLI::App* sub = app.add_subcommand("vehicle", "A simulated vehicle: drives with agv::Planner, takes signed model updates over DDS");
  sub->add_option("--scenario", args->scenario, "Scenario file, shipped name, or 'random' (a new one per episode)");
  sub->add_option("--model", args->model, "The model it starts with");
  sub->add_option("--trust", args->trust, "Trusted public key(s) (agv keygen)")->required()->check(CLI::ExistingFile);
  sub->add_option("--domain", args->domain, "DDS domain id (CYCLONEDDS_URI is honoured)")->check(CLI::Range(0, 230));
  sub->add_option("--seconds", args->seconds, "Run this long")->check(finite_positive());
  sub->add_option("--shadow-decisions", args->shadow_decisions,
                  "Decisions a verified model runs in shadow beside the active one before promotion (0: promote at once)")
      ->check(CLI::Range(0, 1000000));
  sub->add_option("--probation-decisions", args->probation_decisions,
                  "Decisions after a promotion during which rising vetoes, stops or contacts roll back to the previous model (0: none)")
      ->check(CLI::Range(0, 10000000));
  sub->add_option("--id", args->vehicle_id, "Vehicle id on agv/vehicle");
  sub->add_option("--seed", args->seed, "Seed of the random scenarios")->check(seed_check());
  sub->add_flag("--realtime", args->realtime, "Decide at 10 Hz wall clock (default: as fast as it can)");
  sub->add_flag("!--no-shield", args->shield, "Turn the safety shield off");
  sub->add_flag("--json", args->json, "One JSON line per event");
  return [args] { return run_vehicle(*args); };
}

}  // namespace agv::cli
