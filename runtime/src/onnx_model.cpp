// Loading and compiling ONNX models: parse (protobuf), validate everything a
// hostile file could get wrong, then lay out values and steps.
#include "agv/onnx_model.hpp"

#include <onnx/onnx_pb.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <unordered_map>

#include "onnx_plan.hpp"

namespace agv {

std::int64_t TensorInfo::size() const {
  std::int64_t n = 1;
  for (std::int64_t d : shape) n *= d;
  return n;
}

namespace onnx_rt {
namespace {

Status fail(StatusCode code, const std::string& where, const std::string& what) {
  return {code, where.empty() ? what : where + ": " + what};
}

std::string shape_str(const Shape& s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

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

class Compiler {
 public:
  Compiler(const onnx::ModelProto& model, const LoadOptions& opts) : model_(model), opts_(opts) {}

  Result<std::unique_ptr<Plan>> compile() {
    plan_ = std::make_unique<Plan>();
    if (Status s = check_header(); !s.ok()) return s;
    const onnx::GraphProto& g = model_.graph();
    if (g.node_size() > opts_.max_nodes)
      return fail(StatusCode::out_of_range, "graph", std::to_string(g.node_size()) + " nodes exceed the limit");
    for (const auto& init : g.initializer())
      if (Status s = add_initializer(init); !s.ok()) return s;
    for (const auto& in : g.input())
      if (Status s = add_graph_input(in); !s.ok()) return s;
    for (int i = 0; i < g.node_size(); ++i)
      if (Status s = add_node(g.node(i), i); !s.ok()) return s;
    for (const auto& out : g.output()) {
      const auto it = ids_.find(out.name());
      if (it == ids_.end()) return fail(StatusCode::invalid_argument, "graph output '" + out.name() + "'", "is never produced");
      plan_->output_ids.push_back(it->second);
      plan_->outputs.push_back({out.name(), plan_->values[it->second].shape});
    }
    if (plan_->outputs.empty()) return fail(StatusCode::invalid_argument, "graph", "has no outputs");
    fuse_activations();
    for (const auto& p : model_.metadata_props()) plan_->metadata[p.key()] = p.value();
    plan_->ir_version = model_.ir_version();
    return std::move(plan_);
  }

 private:
  Status check_header() {
    if (!model_.has_graph()) return fail(StatusCode::invalid_argument, "model", "has no graph");
    const std::int64_t ir = model_.ir_version();
    if (ir < CompiledModel::kMinIrVersion || ir > CompiledModel::kMaxIrVersion)
      return fail(StatusCode::unsupported, "model", "IR version " + std::to_string(ir) + " outside [" +
                                                        std::to_string(CompiledModel::kMinIrVersion) + ", " +
                                                        std::to_string(CompiledModel::kMaxIrVersion) + "]");
    for (const auto& op : model_.opset_import())
      if (op.domain().empty() || op.domain() == "ai.onnx") plan_->opset = op.version();
    if (plan_->opset < CompiledModel::kMinOpset || plan_->opset > CompiledModel::kMaxOpset)
      return fail(StatusCode::unsupported, "model", "default-domain opset " + std::to_string(plan_->opset) + " outside [" +
                                                        std::to_string(CompiledModel::kMinOpset) + ", " +
                                                        std::to_string(CompiledModel::kMaxOpset) + "]");
    return Status::Ok();
  }

  // Folds an activation that directly follows a fast-path Gemm, and is the
  // only reader of its output, into the Gemm: one pass over the data fewer.
  void fuse_activations() {
    std::vector<int> readers(plan_->values.size(), 0);
    for (const Step& s : plan_->steps)
      for (int id : s.inputs)
        if (id >= 0) ++readers[id];
    for (int id : plan_->output_ids) ++readers[id];
    std::vector<Step> fused;
    for (Step& s : plan_->steps) {
      const bool activation = s.op == OpKind::relu || s.op == OpKind::tanh || s.op == OpKind::sigmoid;
      if (activation && !fused.empty()) {
        Step& prev = fused.back();
        if (prev.op == OpKind::gemm && prev.weight >= 0 && prev.fused == OpKind::copy && prev.output == s.inputs[0] &&
            readers[prev.output] == 1) {
          prev.fused = s.op;
          prev.output = s.output;
          continue;
        }
      }
      fused.push_back(std::move(s));
    }
    plan_->steps = std::move(fused);
  }

  Result<int> add_value(const std::string& name, Shape shape, ValueKind kind, const std::string& where) {
    if (name.empty()) return fail(StatusCode::invalid_argument, where, "a value without a name");
    if (ids_.count(name)) return fail(StatusCode::invalid_argument, where, "value '" + name + "' is defined twice");
    auto n = element_count(shape, opts_.max_tensor_elements, where);
    if (!n.ok()) return n.status();
    Value v{name, std::move(shape), *n, kind, 0};
    if (kind == ValueKind::intermediate) {
      v.index = plan_->arena_size;
      plan_->arena_size += v.size;
      if (plan_->arena_size > opts_.max_total_elements)
        return fail(StatusCode::out_of_range, where, "buffers exceed the total element limit");
    }
    plan_->values.push_back(std::move(v));
    const int id = static_cast<int>(plan_->values.size()) - 1;
    ids_[name] = id;
    return id;
  }

  Result<int> add_constant(const std::string& name, Shape shape, std::vector<float> data, const std::string& where) {
    for (float x : data)
      if (!std::isfinite(x)) return fail(StatusCode::invalid_argument, where, "non-finite weight in '" + name + "'");
    auto id = add_value(name, std::move(shape), ValueKind::constant, where);
    if (!id.ok()) return id;
    plan_->values[*id].index = static_cast<std::int64_t>(plan_->constants.size());
    plan_->parameters += static_cast<std::int64_t>(data.size());
    plan_->constants.push_back(std::move(data));
    return id;
  }

  Result<std::vector<float>> tensor_data(const onnx::TensorProto& t, const Shape& shape, const std::string& where) {
    if (t.data_type() != onnx::TensorProto::FLOAT)
      return fail(StatusCode::unsupported, where, "tensor '" + t.name() + "' has data type " + std::to_string(t.data_type()) + " (only float32)");
    if (t.data_location() == onnx::TensorProto::EXTERNAL)
      return fail(StatusCode::unsupported, where, "tensor '" + t.name() + "' keeps its data in an external file");
    auto n = element_count(shape, opts_.max_tensor_elements, where);
    if (!n.ok()) return n.status();
    std::vector<float> data;
    if (t.has_raw_data()) {
      const std::string& raw = t.raw_data();
      if (raw.size() != static_cast<std::size_t>(*n) * sizeof(float))
        return fail(StatusCode::invalid_argument, where, "tensor '" + t.name() + "' has " + std::to_string(raw.size()) +
                                                             " raw bytes for " + std::to_string(*n) + " floats");
      data.resize(static_cast<std::size_t>(*n));
      std::memcpy(data.data(), raw.data(), raw.size());  // ONNX raw data is little-endian, as is this target
    } else {
      if (t.float_data_size() != *n)
        return fail(StatusCode::invalid_argument, where, "tensor '" + t.name() + "' has " + std::to_string(t.float_data_size()) +
                                                             " floats for shape " + shape_str(shape));
      data.assign(t.float_data().begin(), t.float_data().end());
    }
    return data;
  }

  Status add_initializer(const onnx::TensorProto& t) {
    const std::string where = "initializer '" + t.name() + "'";
    const Shape shape(t.dims().begin(), t.dims().end());
    auto data = tensor_data(t, shape, where);
    if (!data.ok()) return data.status();
    auto id = add_constant(t.name(), shape, std::move(data).value(), where);
    return id.ok() ? Status::Ok() : id.status();
  }

  Status add_graph_input(const onnx::ValueInfoProto& in) {
    if (ids_.count(in.name())) return Status::Ok();  // IR < 4 lists initializers as inputs too
    const std::string where = "graph input '" + in.name() + "'";
    if (!in.type().has_tensor_type()) return fail(StatusCode::unsupported, where, "is not a tensor");
    const auto& tt = in.type().tensor_type();
    if (tt.elem_type() != onnx::TensorProto::FLOAT)
      return fail(StatusCode::unsupported, where, "has element type " + std::to_string(tt.elem_type()) + " (only float32)");
    if (!tt.has_shape()) return fail(StatusCode::unsupported, where, "has no shape");
    Shape shape;
    for (const auto& d : tt.shape().dim()) shape.push_back(d.has_dim_value() ? d.dim_value() : opts_.symbolic_dim);
    auto id = add_value(in.name(), shape, ValueKind::input, where);
    if (!id.ok()) return id.status();
    plan_->values[*id].index = static_cast<std::int64_t>(plan_->input_ids.size());
    plan_->input_ids.push_back(*id);
    plan_->inputs.push_back({in.name(), plan_->values[*id].shape});
    return Status::Ok();
  }

  // --- nodes -----------------------------------------------------------------

  struct NodeContext {
    const onnx::NodeProto& node;
    std::string where;
    std::set<std::string> allowed_attributes;
  };

  Status check_attributes(const NodeContext& c) {
    for (const auto& a : c.node.attribute())
      if (!c.allowed_attributes.count(a.name()))
        return fail(StatusCode::unsupported, c.where, "unsupported attribute '" + a.name() + "'");
    return Status::Ok();
  }
  const onnx::AttributeProto* attribute(const NodeContext& c, const char* name) {
    for (const auto& a : c.node.attribute())
      if (a.name() == name) return &a;
    return nullptr;
  }
  Result<float> float_attr(const NodeContext& c, const char* name, float fallback) {
    const auto* a = attribute(c, name);
    if (!a) return fallback;
    if (a->type() != onnx::AttributeProto::FLOAT || !std::isfinite(a->f()))
      return fail(StatusCode::invalid_argument, c.where, std::string("attribute '") + name + "' must be a finite float");
    return a->f();
  }
  Result<std::int64_t> int_attr(const NodeContext& c, const char* name, std::int64_t fallback) {
    const auto* a = attribute(c, name);
    if (!a) return fallback;
    if (a->type() != onnx::AttributeProto::INT)
      return fail(StatusCode::invalid_argument, c.where, std::string("attribute '") + name + "' must be an int");
    return a->i();
  }

  Result<int> input(const NodeContext& c, int i, bool optional = false) {
    if (i >= c.node.input_size() || c.node.input(i).empty()) {
      if (optional) return -1;
      return fail(StatusCode::invalid_argument, c.where, "missing input " + std::to_string(i));
    }
    const auto it = ids_.find(c.node.input(i));
    if (it == ids_.end())
      return fail(StatusCode::invalid_argument, c.where, "input '" + c.node.input(i) + "' is not defined before this node (unknown value or a cycle)");
    return it->second;
  }

  const Shape& shape(int id) const { return plan_->values[id].shape; }

  Status finish(const NodeContext& c, Step step, const Shape& out_shape) {
    if (c.node.output_size() < 1) return fail(StatusCode::invalid_argument, c.where, "has no output");
    if (c.node.output_size() > 1) return fail(StatusCode::unsupported, c.where, "has more than one output");
    auto id = add_value(c.node.output(0), out_shape, ValueKind::intermediate, c.where);
    if (!id.ok()) return id.status();
    step.output = *id;
    step.where = c.where;
    plan_->steps.push_back(std::move(step));
    return Status::Ok();
  }

  Status add_node(const onnx::NodeProto& node, int index) {
    NodeContext c{node, "node " + std::to_string(index) + " '" + node.name() + "' (" + node.op_type() + ")", {}};
    if (!node.domain().empty() && node.domain() != "ai.onnx")
      return fail(StatusCode::unsupported, c.where, "operator domain '" + node.domain() + "'");
    plan_->operators.push_back(node.op_type());
    const std::string& op = node.op_type();
    if (op == "Gemm") return gemm(c);
    if (op == "MatMul") return matmul(c);
    if (op == "Add") return add(c);
    if (op == "Relu" || op == "Tanh" || op == "Sigmoid" || op == "Identity") return unary(c);
    if (op == "LeakyRelu") return leaky_relu(c);
    if (op == "Clip") return clip(c);
    if (op == "Constant") return constant(c);
    if (op == "Flatten") return flatten(c);
    if (op == "Concat") return concat(c);
    if (op == "Transpose") return transpose(c);
    return fail(StatusCode::unsupported, c.where, "unsupported operator '" + op + "'");
  }

  Status gemm(NodeContext& c) {
    c.allowed_attributes = {"alpha", "beta", "transA", "transB", "broadcast"};
    if (Status s = check_attributes(c); !s.ok()) return s;
    auto a = input(c, 0), b = input(c, 1), bias = input(c, 2, true);
    if (!a.ok()) return a.status();
    if (!b.ok()) return b.status();
    if (!bias.ok()) return bias.status();
    auto alpha = float_attr(c, "alpha", 1.0f), beta = float_attr(c, "beta", 1.0f);
    auto ta = int_attr(c, "transA", 0), tb = int_attr(c, "transB", 0);
    if (!alpha.ok()) return alpha.status();
    if (!beta.ok()) return beta.status();
    if (!ta.ok()) return ta.status();
    if (!tb.ok()) return tb.status();
    const Shape &sa = shape(*a), &sb = shape(*b);
    if (sa.size() != 2 || sb.size() != 2)
      return fail(StatusCode::invalid_argument, c.where, "A and B must be 2-D, got " + shape_str(sa) + " and " + shape_str(sb));
    Step s;
    s.op = OpKind::gemm;
    s.inputs = {*a, *b, *bias};
    s.trans_a = *ta != 0, s.trans_b = *tb != 0;
    s.alpha = *alpha, s.beta = *beta;
    s.M = s.trans_a ? sa[1] : sa[0];
    s.K = s.trans_a ? sa[0] : sa[1];
    const std::int64_t kb = s.trans_b ? sb[1] : sb[0];
    s.N = s.trans_b ? sb[0] : sb[1];
    if (kb != s.K) return fail(StatusCode::mismatch, c.where, "inner dimensions differ: A " + shape_str(sa) + ", B " + shape_str(sb));
    if (*bias >= 0) {
      // C broadcasts unidirectionally to (M, N).
      Shape sc = shape(*bias);
      while (sc.size() < 2) sc.insert(sc.begin(), 1);
      if (sc.size() != 2 || (sc[0] != 1 && sc[0] != s.M) || (sc[1] != 1 && sc[1] != s.N))
        return fail(StatusCode::mismatch, c.where, "C of shape " + shape_str(shape(*bias)) + " does not broadcast to [" +
                                                       std::to_string(s.M) + ", " + std::to_string(s.N) + "]");
      s.c_row_stride = sc[0] == 1 ? 0 : sc[1];
      s.c_col_stride = sc[1] == 1 ? 0 : 1;
    }
    // Fast path: constant B (and C varying only along N) is folded into
    // W = alpha op(B)^T and a bias vector beta C, once.
    const Value& vb = plan_->values[*b];
    if (vb.kind == ValueKind::constant && (*bias < 0 || (plan_->values[*bias].kind == ValueKind::constant && s.c_row_stride == 0))) {
      const std::vector<float>& B = plan_->constants[vb.index];
      Eigen::MatrixXf W(s.N, s.K);
      for (std::int64_t n = 0; n < s.N; ++n)
        for (std::int64_t k = 0; k < s.K; ++k) W(n, k) = s.alpha * (s.trans_b ? B[n * s.K + k] : B[k * s.N + n]);
      s.weight = static_cast<int>(plan_->matrices.size());
      plan_->matrices.push_back(std::move(W));
      if (*bias >= 0) {
        const std::vector<float>& C = plan_->constants[plan_->values[*bias].index];
        Eigen::VectorXf v(s.N);
        for (std::int64_t n = 0; n < s.N; ++n) v(n) = s.beta * C[n * s.c_col_stride];
        s.bias = static_cast<int>(plan_->vectors.size());
        plan_->vectors.push_back(std::move(v));
      }
    }
    const Shape out{s.M, s.N};
    return finish(c, std::move(s), out);
  }

  Status matmul(NodeContext& c) {
    if (Status s = check_attributes(c); !s.ok()) return s;
    auto a = input(c, 0), b = input(c, 1);
    if (!a.ok()) return a.status();
    if (!b.ok()) return b.status();
    const Shape &sa = shape(*a), &sb = shape(*b);
    if (sa.size() != 2 || sb.size() != 2)
      return fail(StatusCode::unsupported, c.where, "only 2-D MatMul is supported, got " + shape_str(sa) + " x " + shape_str(sb));
    if (sa[1] != sb[0]) return fail(StatusCode::mismatch, c.where, "inner dimensions differ: " + shape_str(sa) + " x " + shape_str(sb));
    Step s;
    s.op = OpKind::matmul;
    s.inputs = {*a, *b};
    s.M = sa[0], s.K = sa[1], s.N = sb[1];
    const Shape out{s.M, s.N};
    return finish(c, std::move(s), out);
  }

  Status add(NodeContext& c) {
    if (Status s = check_attributes(c); !s.ok()) return s;
    auto a = input(c, 0), b = input(c, 1);
    if (!a.ok()) return a.status();
    if (!b.ok()) return b.status();
    // Multidirectional (numpy) broadcasting.
    const Shape &sa = shape(*a), &sb = shape(*b);
    const std::size_t rank = std::max(sa.size(), sb.size());
    Shape out(rank);
    Step s;
    s.op = OpKind::add;
    s.inputs = {*a, *b};
    s.broadcast.rank = static_cast<int>(rank);
    std::int64_t stride_a = 1, stride_b = 1;
    for (std::size_t i = rank; i-- > 0;) {
      const std::int64_t da = i + sa.size() >= rank ? sa[i + sa.size() - rank] : 1;
      const std::int64_t db = i + sb.size() >= rank ? sb[i + sb.size() - rank] : 1;
      if (da != db && da != 1 && db != 1)
        return fail(StatusCode::mismatch, c.where, "shapes " + shape_str(sa) + " and " + shape_str(sb) + " do not broadcast");
      out[i] = std::max(da, db);
      s.broadcast.out_dims[i] = out[i];
      s.broadcast.stride_a[i] = da == 1 ? 0 : stride_a;
      s.broadcast.stride_b[i] = db == 1 ? 0 : stride_b;
      stride_a *= da, stride_b *= db;
    }
    return finish(c, std::move(s), out);
  }

  Status unary(NodeContext& c) {
    if (Status s = check_attributes(c); !s.ok()) return s;
    auto x = input(c, 0);
    if (!x.ok()) return x.status();
    Step s;
    const std::string& op = c.node.op_type();
    s.op = op == "Relu" ? OpKind::relu : op == "Tanh" ? OpKind::tanh : op == "Sigmoid" ? OpKind::sigmoid : OpKind::copy;
    s.inputs = {*x};
    return finish(c, std::move(s), shape(*x));
  }

  Status leaky_relu(NodeContext& c) {
    c.allowed_attributes = {"alpha"};
    if (Status s = check_attributes(c); !s.ok()) return s;
    auto x = input(c, 0);
    auto alpha = float_attr(c, "alpha", 0.01f);
    if (!x.ok()) return x.status();
    if (!alpha.ok()) return alpha.status();
    Step s;
    s.op = OpKind::leaky_relu;
    s.inputs = {*x};
    s.leaky_alpha = *alpha;
    return finish(c, std::move(s), shape(*x));
  }

  Status clip(NodeContext& c) {
    c.allowed_attributes = {"min", "max"};  // opset < 11 form
    if (Status s = check_attributes(c); !s.ok()) return s;
    auto x = input(c, 0), lo = input(c, 1, true), hi = input(c, 2, true);
    if (!x.ok()) return x.status();
    if (!lo.ok()) return lo.status();
    if (!hi.ok()) return hi.status();
    for (int id : {*lo, *hi})
      if (id >= 0 && plan_->values[id].size != 1) return fail(StatusCode::invalid_argument, c.where, "min and max must be scalars");
    auto amin = float_attr(c, "min", -INFINITY), amax = float_attr(c, "max", INFINITY);
    if (!amin.ok()) return amin.status();
    if (!amax.ok()) return amax.status();
    Step s;
    s.op = OpKind::clip;
    s.inputs = {*x, *lo, *hi};
    s.clip_min = *amin;
    s.clip_max = *amax;
    return finish(c, std::move(s), shape(*x));
  }

  Status constant(NodeContext& c) {
    c.allowed_attributes = {"value", "value_float", "value_floats"};
    if (Status s = check_attributes(c); !s.ok()) return s;
    if (c.node.output_size() != 1) return fail(StatusCode::invalid_argument, c.where, "needs exactly one output");
    Shape shape;
    std::vector<float> data;
    if (const auto* v = attribute(c, "value")) {
      if (v->type() != onnx::AttributeProto::TENSOR) return fail(StatusCode::invalid_argument, c.where, "'value' must be a tensor");
      shape.assign(v->t().dims().begin(), v->t().dims().end());
      auto d = tensor_data(v->t(), shape, c.where);
      if (!d.ok()) return d.status();
      data = std::move(d).value();
    } else if (const auto* f = attribute(c, "value_float")) {
      data = {f->f()};
    } else if (const auto* fs = attribute(c, "value_floats")) {
      data.assign(fs->floats().begin(), fs->floats().end());
      shape = {static_cast<std::int64_t>(data.size())};
    } else {
      return fail(StatusCode::unsupported, c.where, "needs a float 'value', 'value_float' or 'value_floats'");
    }
    auto id = add_constant(c.node.output(0), shape, std::move(data), c.where);
    return id.ok() ? Status::Ok() : id.status();
  }

  Status flatten(NodeContext& c) {
    c.allowed_attributes = {"axis"};
    if (Status s = check_attributes(c); !s.ok()) return s;
    auto x = input(c, 0);
    auto axis = int_attr(c, "axis", 1);
    if (!x.ok()) return x.status();
    if (!axis.ok()) return axis.status();
    const Shape& sx = shape(*x);
    const std::int64_t r = static_cast<std::int64_t>(sx.size());
    const std::int64_t ax = *axis < 0 ? *axis + r : *axis;
    if (ax < 0 || ax > r) return fail(StatusCode::invalid_argument, c.where, "axis " + std::to_string(*axis) + " out of range for rank " + std::to_string(r));
    std::int64_t outer = 1, inner = 1;
    for (std::int64_t i = 0; i < r; ++i) (i < ax ? outer : inner) *= sx[i];
    Step s;
    s.op = OpKind::copy;
    s.inputs = {*x};
    return finish(c, std::move(s), {outer, inner});
  }

  Status concat(NodeContext& c) {
    c.allowed_attributes = {"axis"};
    if (Status s = check_attributes(c); !s.ok()) return s;
    auto axis = int_attr(c, "axis", 0);
    if (!axis.ok()) return axis.status();
    if (!attribute(c, "axis")) return fail(StatusCode::invalid_argument, c.where, "needs the 'axis' attribute");
    if (c.node.input_size() < 1) return fail(StatusCode::invalid_argument, c.where, "needs inputs");
    Step s;
    s.op = OpKind::concat;
    Shape out;
    for (int i = 0; i < c.node.input_size(); ++i) {
      auto x = input(c, i);
      if (!x.ok()) return x.status();
      const Shape& sx = shape(*x);
      const std::int64_t r = static_cast<std::int64_t>(sx.size());
      const std::int64_t ax = *axis < 0 ? *axis + r : *axis;
      if (ax < 0 || ax >= r) return fail(StatusCode::invalid_argument, c.where, "axis out of range");
      if (i == 0) {
        out = sx;
        out[ax] = 0;
        s.outer = 1;
        for (std::int64_t d = 0; d < ax; ++d) s.outer *= sx[d];
      } else {
        for (std::int64_t d = 0; d < r; ++d)
          if (sx.size() != out.size() || (d != ax && sx[d] != out[d]))
            return fail(StatusCode::mismatch, c.where, "input " + std::to_string(i) + " of shape " + shape_str(sx) + " does not concatenate");
      }
      out[ax] += sx[ax];
      std::int64_t inner = 1;
      for (std::int64_t d = ax; d < r; ++d) inner *= sx[d];
      s.inner.push_back(inner);
      s.inputs.push_back(*x);
    }
    return finish(c, std::move(s), out);
  }

  Status transpose(NodeContext& c) {
    c.allowed_attributes = {"perm"};
    if (Status s = check_attributes(c); !s.ok()) return s;
    auto x = input(c, 0);
    if (!x.ok()) return x.status();
    const Shape& sx = shape(*x);
    const std::size_t r = sx.size();
    Step s;
    s.op = OpKind::transpose;
    s.inputs = {*x};
    s.in_dims = sx;
    if (const auto* p = attribute(c, "perm")) {
      s.perm.assign(p->ints().begin(), p->ints().end());
    } else {
      for (std::size_t i = 0; i < r; ++i) s.perm.push_back(static_cast<std::int64_t>(r - 1 - i));
    }
    std::vector<bool> seen(r, false);
    if (s.perm.size() != r) return fail(StatusCode::invalid_argument, c.where, "perm has the wrong length");
    Shape out(r);
    for (std::size_t i = 0; i < r; ++i) {
      const std::int64_t p = s.perm[i];
      if (p < 0 || p >= static_cast<std::int64_t>(r) || seen[p]) return fail(StatusCode::invalid_argument, c.where, "perm is not a permutation");
      seen[p] = true;
      out[i] = sx[p];
    }
    return finish(c, std::move(s), out);
  }

  const onnx::ModelProto& model_;
  LoadOptions opts_;
  std::unique_ptr<Plan> plan_;
  std::unordered_map<std::string, int> ids_;
};

}  // namespace
}  // namespace onnx_rt

CompiledModel::CompiledModel(std::unique_ptr<onnx_rt::Plan> plan) : plan_(std::move(plan)) {}
CompiledModel::~CompiledModel() = default;

const std::vector<TensorInfo>& CompiledModel::inputs() const { return plan_->inputs; }
const std::vector<TensorInfo>& CompiledModel::outputs() const { return plan_->outputs; }
const std::vector<std::string>& CompiledModel::operators() const { return plan_->operators; }
std::int64_t CompiledModel::parameter_count() const { return plan_->parameters; }
const std::map<std::string, std::string>& CompiledModel::metadata() const { return plan_->metadata; }
std::int64_t CompiledModel::ir_version() const { return plan_->ir_version; }
std::int64_t CompiledModel::opset() const { return plan_->opset; }

Result<std::shared_ptr<const CompiledModel>> CompiledModel::load_bytes(std::span<const std::uint8_t> bytes,
                                                                       const LoadOptions& opts) {
  if (bytes.empty()) return Status{StatusCode::parse_error, "model: empty input"};
  if (bytes.size() > opts.max_model_bytes)
    return Status{StatusCode::out_of_range, "model: " + std::to_string(bytes.size()) + " bytes exceed the limit of " +
                                                std::to_string(opts.max_model_bytes)};
  onnx::ModelProto proto;
  if (!proto.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
    return Status{StatusCode::parse_error, "model: not an ONNX model (protobuf parse failed; truncated or other bytes)"};
  auto plan = onnx_rt::Compiler(proto, opts).compile();
  if (!plan.ok()) return plan.status();
  return std::shared_ptr<const CompiledModel>(new CompiledModel(std::move(plan).value()));
}

Result<std::shared_ptr<const CompiledModel>> CompiledModel::load_file(const std::string& path, const LoadOptions& opts) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return Status{StatusCode::io_error, "cannot open model file '" + path + "'"};
  const std::streamoff size = in.tellg();
  if (size < 0) return Status{StatusCode::io_error, "cannot read model file '" + path + "'"};
  if (static_cast<std::size_t>(size) > opts.max_model_bytes)
    return Status{StatusCode::out_of_range, "model file '" + path + "' is larger than the limit"};
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) return Status{StatusCode::io_error, "cannot read model file '" + path + "'"};
  auto model = load_bytes(bytes, opts);
  if (!model.ok()) return Status{model.status().code(), path + ": " + model.status().message()};
  return model;
}

}  // namespace agv
