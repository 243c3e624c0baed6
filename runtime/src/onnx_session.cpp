// Executing a compiled plan: one kernel per operator over row-major float
// buffers. Nothing here allocates on the actor's path (single-row Gemm is an
// Eigen matrix-vector product over preallocated data).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "agv/onnx_model.hpp"
#include "onnx_plan.hpp"

namespace agv {
namespace onnx_rt {
namespace {

using ColMatrix = Eigen::Map<Eigen::MatrixXf>;
using ConstColMatrix = Eigen::Map<const Eigen::MatrixXf>;
using ConstArray = Eigen::Map<const Eigen::ArrayXf>;
using Array = Eigen::Map<Eigen::ArrayXf>;

// Row-major Y (M x N) is column-major Y^T (N x M): every product below is
// written for the transposes, Y^T = op(B)^T op(A)^T.
void gemm(const Plan& plan, const Step& s, const std::vector<float*>& v) {
  const float* A = v[s.inputs[0]];
  float* Y = v[s.output];
  ColMatrix Yt(Y, s.N, s.M);
  if (s.weight >= 0) {
    const Eigen::MatrixXf& W = plan.matrices[s.weight];  // alpha op(B)^T, N x K
    if (s.M == 1) {  // the actor's case: a matrix-vector product, typed as one
      Eigen::Map<Eigen::VectorXf> y(Y, s.N);
      y.noalias() = W * Eigen::Map<const Eigen::VectorXf>(A, s.K);
    } else if (s.trans_a) Yt.noalias() = W * ConstColMatrix(A, s.M, s.K).transpose();
    else Yt.noalias() = W * ConstColMatrix(A, s.K, s.M);
    if (s.bias >= 0) Yt.colwise() += plan.vectors[s.bias];
    switch (s.fused) {
      case OpKind::relu: Yt = Yt.cwiseMax(0.0f); break;
      case OpKind::tanh: Yt = Yt.array().tanh().matrix(); break;
      case OpKind::sigmoid: Yt = (1.0f / (1.0f + (-Yt.array()).exp())).matrix(); break;
      default: break;
    }
    return;
  }
  const float* B = v[s.inputs[1]];
  // op(A)^T (K x M) and op(B)^T (N x K) as views of the row-major data.
  const ConstColMatrix a_view(A, s.trans_a ? s.M : s.K, s.trans_a ? s.K : s.M);
  const ConstColMatrix b_view(B, s.trans_b ? s.K : s.N, s.trans_b ? s.N : s.K);
  if (!s.trans_a && !s.trans_b) Yt.noalias() = s.alpha * (b_view * a_view);
  else if (!s.trans_a) Yt.noalias() = s.alpha * (b_view.transpose() * a_view);
  else if (!s.trans_b) Yt.noalias() = s.alpha * (b_view * a_view.transpose());
  else Yt.noalias() = s.alpha * (b_view.transpose() * a_view.transpose());
  if (s.inputs[2] >= 0) {
    const float* C = v[s.inputs[2]];
    for (std::int64_t m = 0; m < s.M; ++m)
      for (std::int64_t n = 0; n < s.N; ++n) Y[m * s.N + n] += s.beta * C[m * s.c_row_stride + n * s.c_col_stride];
  }
}

void matmul(const Step& s, const std::vector<float*>& v) {
  ColMatrix Yt(v[s.output], s.N, s.M);
  Yt.noalias() = ConstColMatrix(v[s.inputs[1]], s.N, s.K) * ConstColMatrix(v[s.inputs[0]], s.K, s.M);
}

void add(const Plan& plan, const Step& s, const std::vector<float*>& v) {
  const float* a = v[s.inputs[0]];
  const float* b = v[s.inputs[1]];
  float* y = v[s.output];
  const std::int64_t size = plan.values[s.output].size;
  const Broadcast& bc = s.broadcast;
  if (plan.values[s.inputs[0]].size == size && plan.values[s.inputs[1]].size == size) {
    Array(y, size) = ConstArray(a, size) + ConstArray(b, size);
    return;
  }
  // General broadcast: walk the output with a multi-index (innermost fastest).
  std::array<std::int64_t, kMaxRank> idx{};
  std::int64_t ia = 0, ib = 0;
  for (std::int64_t i = 0; i < size; ++i) {
    y[i] = a[ia] + b[ib];
    for (int d = bc.rank - 1; d >= 0; --d) {
      ia += bc.stride_a[d], ib += bc.stride_b[d];
      if (++idx[d] < bc.out_dims[d]) break;
      ia -= bc.stride_a[d] * bc.out_dims[d], ib -= bc.stride_b[d] * bc.out_dims[d];
      idx[d] = 0;
    }
  }
}

void concat(const Plan& plan, const Step& s, const std::vector<float*>& v) {
  float* y = v[s.output];
  for (std::int64_t o = 0; o < s.outer; ++o)
    for (std::size_t i = 0; i < s.inputs.size(); ++i) {
      const std::int64_t n = s.inner[i];
      std::memcpy(y, v[s.inputs[i]] + o * n, static_cast<std::size_t>(n) * sizeof(float));
      y += n;
    }
  (void)plan;
}

void transpose(const Plan& plan, const Step& s, const std::vector<float*>& v) {
  const float* x = v[s.inputs[0]];
  float* y = v[s.output];
  const int r = static_cast<int>(s.perm.size());
  std::array<std::int64_t, kMaxRank> in_stride{}, out_dims{}, idx{};
  std::int64_t stride = 1;
  for (int d = r - 1; d >= 0; --d) in_stride[d] = stride, stride *= s.in_dims[d];
  for (int d = 0; d < r; ++d) out_dims[d] = s.in_dims[s.perm[d]];
  const std::int64_t size = plan.values[s.output].size;
  for (std::int64_t i = 0; i < size; ++i) {
    std::int64_t src = 0;
    for (int d = 0; d < r; ++d) src += idx[d] * in_stride[s.perm[d]];
    y[i] = x[src];
    for (int d = r - 1; d >= 0; --d) {
      if (++idx[d] < out_dims[d]) break;
      idx[d] = 0;
    }
  }
}

}  // namespace

void execute(const Plan& plan, const Step& s, const std::vector<float*>& v) {
  const std::int64_t n = plan.values[s.output].size;
  auto in = [&] { return ConstArray(v[s.inputs[0]], n); };
  Array out(v[s.output], n);
  switch (s.op) {
    case OpKind::gemm: gemm(plan, s, v); break;
    case OpKind::matmul: matmul(s, v); break;
    case OpKind::add: add(plan, s, v); break;
    case OpKind::relu: out = in().max(0.0f); break;
    case OpKind::leaky_relu: out = (in() >= 0.0f).select(in(), s.leaky_alpha * in()); break;
    case OpKind::tanh: out = in().tanh(); break;
    case OpKind::sigmoid: out = 1.0f / (1.0f + (-in()).exp()); break;
    case OpKind::clip: {
      const float lo = s.inputs[1] >= 0 ? *v[s.inputs[1]] : s.clip_min;
      const float hi = s.inputs[2] >= 0 ? *v[s.inputs[2]] : s.clip_max;
      out = in().max(lo).min(hi);
      break;
    }
    case OpKind::copy: std::memcpy(out.data(), v[s.inputs[0]], static_cast<std::size_t>(n) * sizeof(float)); break;
    case OpKind::concat: concat(plan, s, v); break;
    case OpKind::transpose: transpose(plan, s, v); break;
  }
}

}  // namespace onnx_rt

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
  for (const onnx_rt::Step& step : plan.steps) onnx_rt::execute(plan, step, values_);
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
