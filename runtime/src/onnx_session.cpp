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

}  // namespace agv
