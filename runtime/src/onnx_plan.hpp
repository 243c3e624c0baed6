#pragma once
// The compiled form of an ONNX graph (private to agv_runtime): a table of
// values with static shapes, constant data, and a list of steps in
// topological order. Sessions execute it over their own buffers.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "agv/onnx_model.hpp"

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

enum class OpKind { gemm, matmul, add, relu, leaky_relu, tanh, sigmoid, clip, copy, concat, transpose };

// Strides (in elements) of an input broadcast to an output shape of rank
// `rank`: 0 along broadcast dimensions.
struct Broadcast {
  int rank = 0;
  std::array<std::int64_t, kMaxRank> out_dims{};
  std::array<std::int64_t, kMaxRank> stride_a{}, stride_b{};
};

struct Step {
  OpKind op = OpKind::copy;
  std::string where;        // "node 3 'fc1' (Gemm)", for messages
  std::vector<int> inputs;  // value ids; -1 for an omitted optional input
  int output = -1;
  // Gemm / MatMul: Y (M x N) = alpha op(A) op(B) + beta C
  std::int64_t M = 0, N = 0, K = 0;
  float alpha = 1.0f, beta = 1.0f;
  bool trans_a = false, trans_b = false;
  int weight = -1;          // fast path: W = alpha op(B)^T (N x K), in Plan::matrices
  int bias = -1;            // fast path: beta C as a length-N vector, in Plan::vectors
  OpKind fused = OpKind::copy;  // fast path: an activation folded into this Gemm (copy = none)
  std::int64_t c_row_stride = 0, c_col_stride = 0;  // general path: C broadcast
  Broadcast broadcast;      // Add
  float leaky_alpha = 0.01f;
  float clip_min = -INFINITY, clip_max = INFINITY;  // when not given as inputs
  // Concat: outer count and per-input inner block sizes
  std::int64_t outer = 1;
  std::vector<std::int64_t> inner;
  // Transpose: input dims and the permutation
  std::vector<std::int64_t> in_dims, perm;
};

struct Plan {
  std::vector<Value> values;
  std::vector<Step> steps;
  std::vector<std::vector<float>> constants;
  std::vector<Eigen::MatrixXf> matrices;
  std::vector<Eigen::VectorXf> vectors;
  std::vector<int> input_ids, output_ids;
  std::vector<TensorInfo> inputs, outputs;
  std::vector<std::string> operators;
  std::int64_t arena_size = 0;
  std::int64_t parameters = 0;
  std::int64_t ir_version = 0, opset = 0;
  std::map<std::string, std::string> metadata;
};

// Executes one step; `values` maps value ids to data.
void execute(const Plan& plan, const Step& step, const std::vector<float*>& values);

}  // namespace agv::onnx_rt
