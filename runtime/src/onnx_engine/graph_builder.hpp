#pragma once
// Building a Plan from a graph (private to agv_runtime): the value table with
// its limits, constants from tensors, and NodeCompiler, the view of one node
// that each operator's compile function works through (its attributes, its
// inputs, and the step it adds).
#include <onnx/onnx_pb.h>

#include <initializer_list>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "onnx_engine/plan.hpp"

namespace agv::onnx_rt {

Status fail(StatusCode code, const std::string& where, const std::string& what);
std::string shape_str(const Shape& s);

class GraphBuilder {
 public:
  GraphBuilder(Plan& plan, const LoadOptions& opts) : plan_(plan), opts_(opts) {}

  Result<int> add_value(const std::string& name, Shape shape, ValueKind kind, const std::string& where);
  // Refuses non-finite data (non_finite() then tells why the load failed).
  Result<int> add_constant(const std::string& name, Shape shape, std::vector<float> data, const std::string& where);
  Result<std::vector<float>> tensor_data(const onnx::TensorProto& t, const Shape& shape, const std::string& where) const;
  const int* find(const std::string& name) const;

  Plan& plan() { return plan_; }
  const LoadOptions& options() const { return opts_; }
  bool non_finite() const { return non_finite_; }

 private:
  Plan& plan_;
  LoadOptions opts_;
  std::unordered_map<std::string, int> ids_;
  bool non_finite_ = false;
};

class NodeCompiler {
 public:
  NodeCompiler(GraphBuilder& graph, const onnx::NodeProto& node, std::string where)
      : graph_(graph), node_(node), where_(std::move(where)) {}

  const onnx::NodeProto& node() const { return node_; }
  const LoadOptions& options() const { return graph_.options(); }
  const std::string& where() const { return where_; }
  Status fail(StatusCode code, const std::string& what) const { return onnx_rt::fail(code, where_, what); }

  // Refuses any attribute not named here.
  Status allow_attributes(std::initializer_list<const char*> names) const;
  const onnx::AttributeProto* attribute(const char* name) const;
  Result<float> float_attr(const char* name, float fallback) const;
  Result<std::int64_t> int_attr(const char* name, std::int64_t fallback) const;

  // The value id of input i; -1 when optional and omitted.
  Result<int> input(int i, bool optional = false) const;
  const Value& value(int id) const { return graph_.plan().values[id]; }
  const Shape& shape(int id) const { return value(id).shape; }
  const std::vector<float>& constant(int id) const { return graph_.plan().constants[value(id).index]; }

  // Adds the step with its single output of `out_shape`.
  Status finish(Kernel kernel, OpParams params, std::vector<int> inputs, const Shape& out_shape) const;
  // Adds the node's single output as a constant (Constant).
  Status finish_constant(Shape shape, std::vector<float> data) const;
  Result<std::vector<float>> tensor_data(const onnx::TensorProto& t, const Shape& shape) const {
    return graph_.tensor_data(t, shape, where_);
  }

 private:
  GraphBuilder& graph_;
  const onnx::NodeProto& node_;
  std::string where_;
};

// The operator table: every operator the engine runs, each with the function
// that validates a node and adds its step (onnx_engine/ops/*.cpp, one file per operator).
using CompileFn = Status (*)(const NodeCompiler& c);
struct OperatorDef {
  const char* name;
  CompileFn compile;
};
const OperatorDef* find_operator(const std::string& op_type);

// Per operator (ops/*.cpp).
Status compile_gemm(const NodeCompiler& c);
Status compile_matmul(const NodeCompiler& c);
Status compile_add(const NodeCompiler& c);
Status compile_activation(const NodeCompiler& c);  // Relu, LeakyRelu, Tanh, Sigmoid, Identity
Status compile_clip(const NodeCompiler& c);
Status compile_constant(const NodeCompiler& c);
Status compile_flatten(const NodeCompiler& c);
Status compile_concat(const NodeCompiler& c);
Status compile_transpose(const NodeCompiler& c);

// Shared by the activation operators and a Gemm's fused activation.
void apply_activation(const ActivationParams& a, Eigen::Map<Eigen::ArrayXf> y);
void run_activation(const Plan& plan, const Step& step, const std::vector<float*>& values);

}  // namespace agv::onnx_rt
