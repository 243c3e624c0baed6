// Executing a compiled plan: each step runs its operator's kernel over
// row-major float buffers. Nothing here allocates on the actor's path
// (single-row Gemm is an Eigen matrix-vector product over preallocated data).
#include <algorithm>

#include "agv/onnx_model.hpp"
#include "onnx_engine/plan.hpp"

namespace agv {

Session::Session(std::shared_ptr<const CompiledModel> model) : model_(std::move(model)) {
  const onnx_rt::Plan& plan = model_->plan();
  arena_.resize(static_cast<std::size_t>(plan.arena_size));
  values_.resize(plan.values.size(), nullptr);
  for (std::size_t i = 0; i < plan.values.size(); ++i) {
    const onnx_rt::Value& val = plan.values[i];
    // Steps never write to constants: every step writes a fresh intermediate.
    if (val.kind == onnx_rt::ValueKind::constant) values_[i] = const_cast<float*>(plan.constants[val.index].data());
    if (val.kind == onnx_rt::ValueKind::intermediate) values_[i] = arena_.data() + val.index;
  }
}

Session::~Session() = default;
Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;

Status Session::run(std::span<const std::span<const float>> inputs, std::span<const std::span<float>> outputs) {
  const onnx_rt::Plan& plan = model_->plan();
  if (inputs.size() != plan.input_ids.size() || outputs.size() != plan.output_ids.size())
    return {StatusCode::invalid_argument, "run: the model has " + std::to_string(plan.input_ids.size()) + " inputs and " +
                                              std::to_string(plan.output_ids.size()) + " outputs"};
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const onnx_rt::Value& val = plan.values[plan.input_ids[i]];
    if (inputs[i].size() != static_cast<std::size_t>(val.size))
      return {StatusCode::invalid_argument, "run: input '" + val.name + "' needs " + std::to_string(val.size) + " floats"};
    // Graph inputs are only ever read.
    values_[plan.input_ids[i]] = const_cast<float*>(inputs[i].data());
  }
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const onnx_rt::Value& val = plan.values[plan.output_ids[i]];
    if (outputs[i].size() != static_cast<std::size_t>(val.size))
      return {StatusCode::invalid_argument, "run: output '" + val.name + "' needs " + std::to_string(val.size) + " floats"};
  }
  for (const onnx_rt::Step& step : plan.steps) step.kernel(plan, step, values_);
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const float* src = values_[plan.output_ids[i]];
    std::copy(src, src + outputs[i].size(), outputs[i].begin());
  }
  return Status::Ok();
}

Status Session::run(std::span<const float> input, std::span<float> output) {
  const std::span<const float> in[1] = {input};
  const std::span<float> out[1] = {output};
  return run(in, out);
}

namespace {

bool squashes(onnx_rt::Activation a) { return a == onnx_rt::Activation::tanh || a == onnx_rt::Activation::sigmoid; }

}  // namespace

Status Session::run_unsquashed(std::span<const float> input, std::span<float> output) {
  const onnx_rt::Plan& plan = model_->plan();
  if (plan.steps.empty() || plan.output_ids.size() != 1) return run(input, output);
  const onnx_rt::Step& last = plan.steps.back();
  if (last.output != plan.output_ids[0]) return run(input, output);
  const auto* act = std::get_if<onnx_rt::ActivationParams>(&last.params);
  const auto* gemm = std::get_if<onnx_rt::GemmParams>(&last.params);
  const bool squash_step = act && squashes(act->act);
  const bool fused_squash = gemm && gemm->folded && squashes(gemm->fused.act);
  if (!squash_step && !fused_squash) return run(input, output);
  // Run every step but the last, then the last one without its squashing.
  if (Status s = run(input, output); !s.ok()) return s;  // checks sizes, fills the intermediates
  if (squash_step) {
    const float* pre = values_[last.inputs[0]];
    std::copy(pre, pre + output.size(), output.begin());
    return Status::Ok();
  }
  onnx_rt::Step plain = last;
  std::get<onnx_rt::GemmParams>(plain.params).fused = {};
  plain.kernel(plan, plain, values_);
  const float* pre = values_[last.output];
  std::copy(pre, pre + output.size(), output.begin());
  return Status::Ok();
}

}  // namespace agv
