#include "onnx_engine/graph_builder.hpp"

#include <cmath>
#include <cstring>

namespace agv::onnx_rt {

Status fail(StatusCode code, const std::string& where, const std::string& what) {
  return {code, where.empty() ? what : where + ": " + what};
}

std::string shape_str(const Shape& s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

namespace {

// Element count with overflow and limit checks.
Result<std::int64_t> element_count(const Shape& shape, std::int64_t limit, const std::string& where) {
  if (shape.size() > static_cast<std::size_t>(kMaxRank))
    return fail(StatusCode::unsupported, where, "rank " + std::to_string(shape.size()) + " exceeds " + std::to_string(kMaxRank));
  std::int64_t n = 1;
  for (std::int64_t d : shape) {
    if (d <= 0) return fail(StatusCode::unsupported, where, "dimension " + std::to_string(d) + " in shape " + shape_str(shape) + " (only positive static dims)");
    if (n > limit / d) return fail(StatusCode::out_of_range, where, "shape " + shape_str(shape) + " exceeds the element limit");
    n *= d;
  }
  return n;
}

const OperatorDef kOperators[] = {
    {"Gemm", compile_gemm},           {"MatMul", compile_matmul},         {"Add", compile_add},
    {"Relu", compile_activation},     {"LeakyRelu", compile_activation},  {"Tanh", compile_activation},
    {"Sigmoid", compile_activation},  {"Identity", compile_activation},   {"Clip", compile_clip},
    {"Constant", compile_constant},   {"Flatten", compile_flatten},       {"Concat", compile_concat},
    {"Transpose", compile_transpose},
};

}  // namespace

const OperatorDef* find_operator(const std::string& op_type) {
  for (const OperatorDef& op : kOperators)
    if (op_type == op.name) return &op;
  return nullptr;
}

// --- GraphBuilder ------------------------------------------------------------

Result<int> GraphBuilder::add_value(const std::string& name, Shape shape, ValueKind kind, const std::string& where) {
  if (name.empty()) return fail(StatusCode::invalid_argument, where, "a value without a name");
  if (ids_.count(name)) return fail(StatusCode::invalid_argument, where, "value '" + name + "' is defined twice");
  AGV_ASSIGN_OR_RETURN(const std::int64_t n, element_count(shape, opts_.max_tensor_elements, where));
  Value v{name, std::move(shape), n, kind, 0};
  if (kind == ValueKind::intermediate) {
    v.index = plan_.arena_size;
    plan_.arena_size += v.size;
    if (plan_.arena_size > opts_.max_total_elements) return fail(StatusCode::out_of_range, where, "buffers exceed the total element limit");
  }
  plan_.values.push_back(std::move(v));
  const int id = static_cast<int>(plan_.values.size()) - 1;
  ids_[name] = id;
  return id;
}

Result<int> GraphBuilder::add_constant(const std::string& name, Shape shape, std::vector<float> data, const std::string& where) {
  for (float x : data)
    if (!std::isfinite(x)) {
      non_finite_ = true;
      return fail(StatusCode::invalid_argument, where, "non-finite weight in '" + name + "'");
    }
  AGV_ASSIGN_OR_RETURN(const int id, add_value(name, std::move(shape), ValueKind::constant, where));
  plan_.values[id].index = static_cast<std::int64_t>(plan_.constants.size());
  plan_.parameters += static_cast<std::int64_t>(data.size());
  plan_.constants.push_back(std::move(data));
  return id;
}

Result<std::vector<float>> GraphBuilder::tensor_data(const onnx::TensorProto& t, const Shape& shape, const std::string& where) const {
  if (t.data_type() != onnx::TensorProto::FLOAT)
    return fail(StatusCode::unsupported, where, "tensor '" + t.name() + "' has data type " + std::to_string(t.data_type()) + " (only float32)");
  if (t.data_location() == onnx::TensorProto::EXTERNAL)
    return fail(StatusCode::unsupported, where, "tensor '" + t.name() + "' keeps its data in an external file");
  AGV_ASSIGN_OR_RETURN(const std::int64_t n, element_count(shape, opts_.max_tensor_elements, where));
  std::vector<float> data;
  if (t.has_raw_data()) {
    const std::string& raw = t.raw_data();
    if (raw.size() != static_cast<std::size_t>(n) * sizeof(float))
      return fail(StatusCode::invalid_argument, where, "tensor '" + t.name() + "' has " + std::to_string(raw.size()) + " raw bytes for " +
                                                           std::to_string(n) + " floats");
    data.resize(static_cast<std::size_t>(n));
    std::memcpy(data.data(), raw.data(), raw.size());  // ONNX raw data is little-endian, as is this target
  } else {
    if (t.float_data_size() != n)
      return fail(StatusCode::invalid_argument, where, "tensor '" + t.name() + "' has " + std::to_string(t.float_data_size()) +
                                                           " floats for shape " + shape_str(shape));
    data.assign(t.float_data().begin(), t.float_data().end());
  }
  return data;
}

const int* GraphBuilder::find(const std::string& name) const {
  const auto it = ids_.find(name);
  return it == ids_.end() ? nullptr : &it->second;
}

// --- NodeCompiler ------------------------------------------------------------

Status NodeCompiler::allow_attributes(std::initializer_list<const char*> names) const {
  for (const auto& a : node_.attribute()) {
    bool known = false;
    for (const char* n : names) known = known || a.name() == n;
    if (!known) return fail(StatusCode::unsupported, "unsupported attribute '" + a.name() + "'");
  }
  return Status::Ok();
}

const onnx::AttributeProto* NodeCompiler::attribute(const char* name) const {
  for (const auto& a : node_.attribute())
    if (a.name() == name) return &a;
  return nullptr;
}

Result<float> NodeCompiler::float_attr(const char* name, float fallback) const {
  const auto* a = attribute(name);
  if (!a) return fallback;
  if (a->type() != onnx::AttributeProto::FLOAT || !std::isfinite(a->f()))
    return fail(StatusCode::invalid_argument, std::string("attribute '") + name + "' must be a finite float");
  return a->f();
}

Result<std::int64_t> NodeCompiler::int_attr(const char* name, std::int64_t fallback) const {
  const auto* a = attribute(name);
  if (!a) return fallback;
  if (a->type() != onnx::AttributeProto::INT) return fail(StatusCode::invalid_argument, std::string("attribute '") + name + "' must be an int");
  return a->i();
}

Result<int> NodeCompiler::input(int i, bool optional) const {
  if (i >= node_.input_size() || node_.input(i).empty()) {
    if (optional) return -1;
    return fail(StatusCode::invalid_argument, "missing input " + std::to_string(i));
  }
  const int* id = graph_.find(node_.input(i));
  if (!id) return fail(StatusCode::invalid_argument, "input '" + node_.input(i) + "' is not defined before this node (unknown value or a cycle)");
  return *id;
}

Status NodeCompiler::finish(Kernel kernel, OpParams params, std::vector<int> inputs, const Shape& out_shape) const {
  if (node_.output_size() < 1) return fail(StatusCode::invalid_argument, "has no output");
  if (node_.output_size() > 1) return fail(StatusCode::unsupported, "has more than one output");
  AGV_ASSIGN_OR_RETURN(const int id, graph_.add_value(node_.output(0), out_shape, ValueKind::intermediate, where_));
  graph_.plan().steps.push_back(Step{kernel, std::move(params), where_, std::move(inputs), id});
  return Status::Ok();
}

Status NodeCompiler::finish_constant(Shape shape, std::vector<float> data) const {
  if (node_.output_size() != 1) return fail(StatusCode::invalid_argument, "needs exactly one output");
  return graph_.add_constant(node_.output(0), std::move(shape), std::move(data), where_).status();
}

}  // namespace agv::onnx_rt
