// agv onnx check MODEL [--contract] | agv onnx run MODEL --input a.pb ... [--expect b.pb ...]
// agv onnx stamp MODEL --out FILE [--version N] [--force]
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "agv/model_contract.hpp"
#include "agv/planner.hpp"
#include "cli/arg_checks.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"
#include "eval/evaluation.hpp"
#include "eval/suites.hpp"
#include "export/actor_export.hpp"
#include "export/tensor_file.hpp"
#include "files/atomic_file.hpp"
#include "files/small_file.hpp"
#include "sim/environment.hpp"

namespace agv::cli {
namespace {

struct OnnxArgs {
  std::string model;
  std::vector<std::string> inputs, expects;
  double rtol = 1e-3, atol = 1e-5;
  bool json = false;
  bool contract = false;
  std::string out;
  std::string version;
  bool force = false;
};

// What a vehicle with the simulator's sensor and the default action decode
// checks before a model drives: the contract, then the self-test.
PlannerConfig vehicle_checks() {
  PlannerConfig cfg;
  cfg.spec = sim::state_spec_for(sim::EnvConfig{});
  return cfg;
}

int fail(const Status& s) { return cli::fail("onnx", s); }

nlohmann::json info_json(const TensorInfo& t) { return {{"name", t.name}, {"shape", t.shape}}; }

int run_check(const OnnxArgs& a) {
  auto model = CompiledModel::load_file(a.model);
  if (!model.ok()) {
    if (a.json) std::cout << nlohmann::json{{"valid", false}, {"reason", to_string(model.error().fault)}, {"error", model.error().message()}}.dump() << "\n";
    return fail(model.status());
  }
  const CompiledModel& m = **model;
  nlohmann::json checks;
  if (a.contract) {
    auto planner = Planner::create(*model, vehicle_checks());
    if (!planner.ok()) {
      if (a.json) std::cout << nlohmann::json{{"valid", false}, {"reason", to_string(planner.error().fault)}, {"error", planner.error().message()}}.dump() << "\n";
      else std::fprintf(stderr, "agv onnx: %s refused (%s): %s\n", a.model.c_str(), to_string(planner.error().fault), planner.error().message().c_str());
      return 1;
    }
    const SelfTestReport r = *run_model_self_test(*model);
    checks = {{"contract", true}, {"golden_pairs", r.golden_pairs}, {"worst_error", r.worst_error}, {"max_abs_parameter", r.max_abs_parameter}};
  }
  if (a.json) {
    nlohmann::json j;
    j["valid"] = true;
    if (a.contract) j["checks"] = checks;
    j["ir_version"] = m.ir_version();
    j["opset"] = m.opset();
    for (const auto& t : m.inputs()) j["inputs"].push_back(info_json(t));
    for (const auto& t : m.outputs()) j["outputs"].push_back(info_json(t));
    j["operators"] = m.operators();
    j["parameters"] = m.parameter_count();
    j["metadata"] = m.metadata();
    std::cout << j.dump() << "\n";
    return 0;
  }
  auto shape = [](const TensorInfo& t) {
    std::string s;
    for (std::size_t i = 0; i < t.shape.size(); ++i)  // a named dimension by its name: it takes any size at `onnx run`
      s += (i ? "x" : "") + (i < t.dim_params.size() && !t.dim_params[i].empty() ? t.dim_params[i] : std::to_string(t.shape[i]));
    return s;
  };
  std::printf("%s: valid ONNX model (IR %lld, opset %lld)\n", a.model.c_str(), static_cast<long long>(m.ir_version()),
              static_cast<long long>(m.opset()));
  for (const auto& t : m.inputs()) std::printf("  input  %-12s %s\n", t.name.c_str(), shape(t).c_str());
  for (const auto& t : m.outputs()) std::printf("  output %-12s %s\n", t.name.c_str(), shape(t).c_str());
  std::printf("  operators:");
  for (const auto& op : m.operators()) std::printf(" %s", op.c_str());
  std::printf("\n  parameters: %lld\n", static_cast<long long>(m.parameter_count()));
  if (a.contract)
    std::printf("  contract: matches this vehicle; self-test: %d golden pairs reproduced (worst %.2g before squashing), max |weight| %.3g\n",
                checks["golden_pairs"].get<int>(), checks["worst_error"].get<double>(), checks["max_abs_parameter"].get<double>());
  for (const auto& [k, v] : m.metadata())
    std::printf("  metadata %s = %s\n", k.c_str(), v.size() > 60 ? (v.substr(0, 57) + "...").c_str() : v.c_str());
  return 0;
}

// The named dimensions of the model's inputs bound to the sizes the input
// files have (a batch of 5 in input_0.pb binds "N" to 5), or why they cannot be.
Result<std::map<std::string, std::int64_t>> bind_named_dims(const CompiledModel& m, const std::vector<Tensor>& inputs,
                                                            const std::vector<std::string>& files) {
  std::map<std::string, std::int64_t> dims;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const TensorInfo& info = m.inputs()[i];
    if (inputs[i].shape.size() != info.dim_params.size()) continue;  // the size check below names it
    for (std::size_t d = 0; d < info.dim_params.size(); ++d) {
      const std::string& name = info.dim_params[d];
      if (name.empty()) continue;
      const auto [it, fresh] = dims.emplace(name, inputs[i].shape[d]);
      if (!fresh && it->second != inputs[i].shape[d])
        return Status{StatusCode::mismatch, files[i] + " gives dimension '" + name + "' the size " + std::to_string(inputs[i].shape[d]) +
                                                ", an earlier input " + std::to_string(it->second)};
    }
  }
  return dims;
}

int run_run(const OnnxArgs& a) {
  auto model = CompiledModel::load_file(a.model);
  if (!model.ok()) return fail(model.status());
  if (a.inputs.size() != (*model)->inputs().size())
    return fail({StatusCode::invalid_argument, "the model takes " + std::to_string((*model)->inputs().size()) + " inputs, got " +
                                                   std::to_string(a.inputs.size()) + " --input files"});
  if (!a.expects.empty() && a.expects.size() != (*model)->outputs().size())
    return fail({StatusCode::invalid_argument, "give one --expect per model output (" + std::to_string((*model)->outputs().size()) + ")"});
  std::vector<Tensor> inputs;
  for (const std::string& file : a.inputs) {
    auto t = read_tensor_file(file);
    if (!t.ok()) return fail(t.status());
    inputs.push_back(std::move(t).value());
  }
  auto dims = bind_named_dims(**model, inputs, a.inputs);
  if (!dims.ok()) return fail(dims.status());
  if (!dims->empty()) {  // compiled again, for the sizes these inputs have
    LoadOptions opts;
    opts.dims = *dims;
    model = CompiledModel::load_file(a.model, opts);
    if (!model.ok()) return fail(model.status());
  }
  const CompiledModel& m = **model;
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    const Tensor* t = &inputs[i];
    if (static_cast<std::int64_t>(t->data.size()) != m.inputs()[i].size())
      return fail({StatusCode::mismatch, a.inputs[i] + " holds " + std::to_string(t->data.size()) + " floats, input '" +
                                             m.inputs()[i].name + "' needs " + std::to_string(m.inputs()[i].size())});
  }
  std::vector<std::vector<float>> outputs;
  for (const auto& o : m.outputs()) outputs.emplace_back(static_cast<std::size_t>(o.size()));
  std::vector<std::span<const float>> in;
  for (const Tensor& t : inputs) in.emplace_back(t.data);
  std::vector<std::span<float>> out;
  for (auto& o : outputs) out.emplace_back(o);
  Session session(*model);
  if (Status s = session.run(in, out); !s.ok()) return fail(s);

  bool match = true;
  nlohmann::json j;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    nlohmann::json o = {{"name", m.outputs()[i].name}, {"shape", m.outputs()[i].shape}, {"data", outputs[i]}};
    if (!a.expects.empty()) {
      auto e = read_tensor_file(a.expects[i]);
      if (!e.ok()) return fail(e.status());
      long worst = -1;
      const bool ok = all_close(outputs[i], e->data, a.rtol, a.atol, &worst);
      o["matches"] = ok;
      if (!ok) o["worst_index"] = worst;
      match = match && ok;
    }
    j["outputs"].push_back(o);
  }
  if (!a.expects.empty()) j["match"] = match;
  if (a.json) {
    std::cout << j.dump() << "\n";
  } else {
    for (const auto& o : j["outputs"]) {
      std::printf("%s %s:", o["name"].get<std::string>().c_str(), o["shape"].dump().c_str());
      int shown = 0;
      for (const auto& v : o["data"]) {
        if (shown++ == 16) {
          std::printf(" ...");
          break;
        }
        std::printf(" %.6g", v.get<double>());
      }
      if (o.contains("matches")) std::printf("  [%s]", o["matches"].get<bool>() ? "matches" : "MISMATCH");
      std::printf("\n");
    }
  }
  return match ? 0 : 1;
}

// Re-exports an MLP with today's contract and self-test metadata (for models
// trained elsewhere, or exported before the self-test had a golden set).
int run_stamp(const OnnxArgs& a) {
  if (std::filesystem::exists(a.out) && !a.force)
    return fail({StatusCode::invalid_argument, "'" + a.out + "' exists; give --force to replace it"});
  auto bytes = files::read_small_file(a.model, LoadOptions{}.max_model_bytes);
  if (!bytes.ok()) return fail(bytes.status());
  auto mlp = exporter::mlp_from_onnx(*bytes);
  if (!mlp.ok()) return fail({mlp.status().code(), a.model + ": " + mlp.status().message()});
  const PlannerConfig vehicle = vehicle_checks();
  exporter::ActorExport e;
  e.layers = mlp->layers;
  const auto meta = [&](const char* key) { return mlp->metadata.count(key) ? mlp->metadata.at(key) : std::string(); };
  const std::string version = a.version.empty() ? meta(metadata_keys::model_version) : a.version;
  auto v = parse_model_version(version.empty() ? "1" : version);
  if (!v.ok()) return fail(v.status());
  e.model_version = static_cast<std::int64_t>(*v);
  e.training_step = std::atoll(meta(metadata_keys::training_step).c_str());
  for (const auto& [k, val] : mlp->metadata)
    if (k.rfind("agv.golden", 0) != 0 && k != metadata_keys::parameter_digest && k != metadata_keys::max_abs_parameter) e.extra_metadata[k] = val;
  // Twice: with synthetic golden states, then with states of real scenes,
  // the first export driving the validation mix (seed set 0), a state every
  // 4 steps, so the golden set covers the units real scenes use.
  auto first = exporter::export_actor(e);
  if (!first.ok()) return fail(first.status());
  auto drafted = CompiledModel::load_bytes({reinterpret_cast<const std::uint8_t*>(first->data()), first->size()});
  if (!drafted.ok()) return fail(drafted.status());
  auto factory = eval::planner_factory("drl", *drafted);
  if (!factory.ok()) return fail(factory.status());
  std::vector<eval::EpisodeRecord> records;
  if (auto s = eval::evaluate(*factory, eval::validation_mix(40), {}, &records, {.state_every = 4}); !s.ok()) return fail(s.status());
  std::vector<float> flat;
  for (const auto& r : records) flat.insert(flat.end(), r.states.begin(), r.states.end());
  const Eigen::Index size = vehicle.spec.size();
  e.probe_states = Eigen::Map<const Eigen::MatrixXf>(flat.data(), size, static_cast<Eigen::Index>(flat.size()) / size);
  auto out = exporter::export_actor(e);
  if (!out.ok()) return fail(out.status());
  // What a vehicle will check, before the file exists.
  auto model = CompiledModel::load_bytes({reinterpret_cast<const std::uint8_t*>(out->data()), out->size()});
  if (!model.ok()) return fail(model.status());
  if (auto planner = Planner::create(*model, vehicle); !planner.ok()) return fail(planner.status());
  if (Status s = files::write_file_atomic(a.out, *out); !s.ok()) return fail(s);
  const auto& md = (*model)->metadata();
  std::printf("wrote %s: version %llu, %s golden pairs (%s hidden units uncovered), parameter digest %s\n", a.out.c_str(),
              static_cast<unsigned long long>(*v), md.at(metadata_keys::golden_pairs).c_str(),
              md.at(metadata_keys::golden_uncovered_units).c_str(), md.at(metadata_keys::parameter_digest).c_str());
  return 0;
}

}  // namespace

Runner add_onnx_command(CLI::App& app) {
  auto args = std::make_shared<OnnxArgs>();
  CLI::App* sub = app.add_subcommand("onnx", "Inspect and run ONNX models with the runtime's engine");
  sub->require_subcommand(1);
  CLI::App* check = sub->add_subcommand("check", "Validate a model: inputs, outputs, operators, parameter count");
  check->add_option("model", args->model, "ONNX model file")->required();
  check->add_flag("--json", args->json, "Print one JSON object");
  check->add_flag("--contract", args->contract,
                  "Also run a vehicle's checks: the contract (state spec, tentacles, action decode) and the self-test "
                  "(parameter digest and bounds, golden set); exit 1 with the reason when refused");
  CLI::App* run = sub->add_subcommand("run", "Run a model on serialized TensorProto inputs (the ONNX node-test layout)");
  run->add_option("model", args->model, "ONNX model file")->required();
  run->add_option("--input", args->inputs, "input_K.pb, one per graph input in order")->required();
  run->add_option("--expect", args->expects, "output_K.pb to compare against (exit 1 on a mismatch)");
  run->add_option("--rtol", args->rtol, "relative tolerance")->check(CLI::NonNegativeNumber);
  run->add_option("--atol", args->atol, "absolute tolerance")->check(CLI::NonNegativeNumber);
  run->add_flag("--json", args->json, "Print one JSON object");
  CLI::App* stamp = sub->add_subcommand("stamp", "Re-export an MLP with the contract and self-test metadata a vehicle checks");
  stamp->add_option("model", args->model, "ONNX model file (a Gemm + activation chain)")->required();
  stamp->add_option("--out", args->out, "Where to write the stamped model")->required();
  stamp->add_option("--version", args->version, "agv.model_version of the new file (default: the model's own, else 1)");
  stamp->add_flag("--force", args->force, "Replace --out if it exists");
  return [args, check, stamp] { return check->parsed() ? run_check(*args) : stamp->parsed() ? run_stamp(*args) : run_run(*args); };
}

}  // namespace agv::cli
