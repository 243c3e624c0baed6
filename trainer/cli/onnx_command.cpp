// agv onnx check MODEL | agv onnx run MODEL --input a.pb ... [--expect b.pb ...]
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "agv/onnx_model.hpp"
#include "export/tensor_file.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"

namespace agv::cli {
namespace {

struct OnnxArgs {
  std::string model;
  std::vector<std::string> inputs, expects;
  double rtol = 1e-3, atol = 1e-5;
  bool json = false;
};

int fail(const Status& s) { return cli::fail("onnx", s); }

nlohmann::json info_json(const TensorInfo& t) { return {{"name", t.name}, {"shape", t.shape}}; }

int run_check(const OnnxArgs& a) {
  auto model = CompiledModel::load_file(a.model);
  if (!model.ok()) return fail(model.status());
  const CompiledModel& m = **model;
  if (a.json) {
    nlohmann::json j;
    j["valid"] = true;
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
    for (std::size_t i = 0; i < t.shape.size(); ++i) s += (i ? "x" : "") + std::to_string(t.shape[i]);
    return s;
  };
  std::printf("%s: valid ONNX model (IR %lld, opset %lld)\n", a.model.c_str(), static_cast<long long>(m.ir_version()),
              static_cast<long long>(m.opset()));
  for (const auto& t : m.inputs()) std::printf("  input  %-12s %s\n", t.name.c_str(), shape(t).c_str());
  for (const auto& t : m.outputs()) std::printf("  output %-12s %s\n", t.name.c_str(), shape(t).c_str());
  std::printf("  operators:");
  for (const auto& op : m.operators()) std::printf(" %s", op.c_str());
  std::printf("\n  parameters: %lld\n", static_cast<long long>(m.parameter_count()));
  for (const auto& [k, v] : m.metadata())
    std::printf("  metadata %s = %s\n", k.c_str(), v.size() > 60 ? (v.substr(0, 57) + "...").c_str() : v.c_str());
  return 0;
}

int run_run(const OnnxArgs& a) {
  auto model = CompiledModel::load_file(a.model);
  if (!model.ok()) return fail(model.status());
  const CompiledModel& m = **model;
  if (a.inputs.size() != m.inputs().size())
    return fail({StatusCode::invalid_argument, "the model takes " + std::to_string(m.inputs().size()) + " inputs, got " +
                                                   std::to_string(a.inputs.size()) + " --input files"});
  if (!a.expects.empty() && a.expects.size() != m.outputs().size())
    return fail({StatusCode::invalid_argument, "give one --expect per model output (" + std::to_string(m.outputs().size()) + ")"});
  std::vector<Tensor> inputs;
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    auto t = read_tensor_file(a.inputs[i]);
    if (!t.ok()) return fail(t.status());
    if (static_cast<std::int64_t>(t->data.size()) != m.inputs()[i].size())
      return fail({StatusCode::mismatch, a.inputs[i] + " holds " + std::to_string(t->data.size()) + " floats, input '" +
                                             m.inputs()[i].name + "' needs " + std::to_string(m.inputs()[i].size())});
    inputs.push_back(std::move(t).value());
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

}  // namespace

Runner add_onnx_command(CLI::App& app) {
  auto args = std::make_shared<OnnxArgs>();
  CLI::App* sub = app.add_subcommand("onnx", "Inspect and run ONNX models with the runtime's engine");
  sub->require_subcommand(1);
  CLI::App* check = sub->add_subcommand("check", "Validate a model: inputs, outputs, operators, parameter count");
  check->add_option("model", args->model, "ONNX model file")->required();
  check->add_flag("--json", args->json, "Print one JSON object");
  CLI::App* run = sub->add_subcommand("run", "Run a model on serialized TensorProto inputs (the ONNX node-test layout)");
  run->add_option("model", args->model, "ONNX model file")->required();
  run->add_option("--input", args->inputs, "input_K.pb, one per graph input in order")->required();
  run->add_option("--expect", args->expects, "output_K.pb to compare against (exit 1 on a mismatch)");
  run->add_option("--rtol", args->rtol, "relative tolerance")->check(CLI::NonNegativeNumber);
  run->add_option("--atol", args->atol, "absolute tolerance")->check(CLI::NonNegativeNumber);
  run->add_flag("--json", args->json, "Print one JSON object");
  return [args, check] { return check->parsed() ? run_check(*args) : run_run(*args); };
}

}  // namespace agv::cli
