#pragma once
// The compiled form of an ONNX graph (private to agv_runtime): a table of
// values with static shapes, constant data, and a list of steps in
// topological order. Each step carries its operator's kernel and that
// operator's own parameters; sessions execute the steps over their own
// buffers.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "agv/onnx_model.hpp"
#include "onnx_engine/matvec.hpp"

namespace agv::onnx_rt {

constexpr int kMaxRank = 8;
using Shape = std::vector<std::int64_t>;

enum class ValueKind { input, constant, intermediate };

struct Value {
  std::string name;
  Shape shape;
  std::int64_t size = 1;
  ValueKind kind = ValueKind::intermediate;
  std::int64_t index = 0;  // input number, constant number, or arena offset
};

// Elementwise activations: the operators of that name, and what a Gemm may
// have fused into it (ops/activation.cpp applies them, for both).
enum class Activation { none, relu, leaky_relu, tanh, sigmoid };

struct ActivationParams {
  Activation act = Activation::none;  // none: Identity (a copy)
  float alpha = 0.01f;                // LeakyRelu's slope
};

// Y (M x N) = alpha op(A) op(B) + beta C. With B (and C) constant the
// product is folded at load into W = alpha op(B)^T and b = beta C.
struct GemmParams {
  std::int64_t M = 0, N = 0, K = 0;
  float alpha = 1.0f, beta = 1.0f;
  bool trans_a = false, trans_b = false;
  bool folded = false;                 // W and b below hold the constants
  Eigen::MatrixXf W;                   // N x K
  Eigen::VectorXf b;                   // N (empty: no C)
  ActivationParams fused;              // applied to Y (folded form only)
  bool use_matvec = false;             // folded at batch 1: the CPU's kernel (matvec.hpp)
  PackedMatVec matvec;
  std::int64_t c_row_stride = 0, c_col_stride = 0;  // general form: C broadcast
};

struct MatMulParams {
  std::int64_t M = 0, N = 0, K = 0;
};

// Strides (in elements) of both inputs broadcast to the output shape: 0 along
// broadcast dimensions.
struct AddParams {
  int rank = 0;
  std::array<std::int64_t, kMaxRank> out_dims{};
  std::array<std::int64_t, kMaxRank> stride_a{}, stride_b{};
};

struct ClipParams {
  float min = -INFINITY, max = INFINITY;  // when not given as inputs
};

struct ConcatParams {
  std::int64_t outer = 1;
  std::vector<std::int64_t> inner;  // per input: the block copied per outer index
};

struct TransposeParams {
  std::vector<std::int64_t> in_dims, perm;
};

using OpParams = std::variant<ActivationParams, GemmParams, MatMulParams, AddParams, ClipParams, ConcatParams, TransposeParams>;

struct Plan;
struct Step;
// Runs one step; `values` maps value ids to their data during a run.
using Kernel = void (*)(const Plan& plan, const Step& step, const std::vector<float*>& values);

struct Step {
  Kernel kernel = nullptr;
  OpParams params;
  std::string where;        // "node 3 'fc1' (Gemm)", for messages
  std::vector<int> inputs;  // value ids; -1 for an omitted optional input
  int output = -1;
};

struct Plan {
  std::vector<Value> values;
  std::vector<Step> steps;
  std::vector<std::vector<float>> constants;
  std::vector<int> input_ids, output_ids;
  std::vector<TensorInfo> inputs, outputs;
  std::vector<std::string> operators;
  std::int64_t arena_size = 0;
  std::int64_t parameters = 0;
  std::uint64_t parameter_digest = 0;  // FNV-1a 64 over the initializers' floats, in file order
  std::int64_t ir_version = 0, opset = 0;
  std::map<std::string, std::string> metadata;
};

}  // namespace agv::onnx_rt
