// Loading and compiling ONNX models: parse (protobuf), validate everything a
// hostile file could get wrong, then lay out values and steps. Each
// operator's checks and kernel live in onnx_engine/ops/, found through the operator
// table (onnx_engine/graph_builder.hpp).
#include "agv/onnx_model.hpp"

#include <onnx/onnx_pb.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "agv/fnv1a.hpp"
#include "onnx_engine/graph_builder.hpp"
#include "onnx_engine/matvec.hpp"

namespace agv {

bool kernels_available(const std::string& name) { return onnx_rt::matvec_isa(name).ok(); }

std::int64_t TensorInfo::size() const {
  std::int64_t n = 1;
  for (std::int64_t d : shape) n *= d;
  return n;
}

namespace onnx_rt {
namespace {

Status check_header(const onnx::ModelProto& model, Plan& plan) {
  if (!model.has_graph()) return fail(StatusCode::invalid_argument, "model", "has no graph");
  const std::int64_t ir = model.ir_version();
  if (ir < CompiledModel::kMinIrVersion || ir > CompiledModel::kMaxIrVersion)
    return fail(StatusCode::unsupported, "model", "IR version " + std::to_string(ir) + " outside [" +
                                                      std::to_string(CompiledModel::kMinIrVersion) + ", " +
                                                      std::to_string(CompiledModel::kMaxIrVersion) + "]");
  for (const auto& op : model.opset_import())
    if (op.domain().empty() || op.domain() == "ai.onnx") plan.opset = op.version();
  if (plan.opset < CompiledModel::kMinOpset || plan.opset > CompiledModel::kMaxOpset)
    return fail(StatusCode::unsupported, "model", "default-domain opset " + std::to_string(plan.opset) + " outside [" +
                                                      std::to_string(CompiledModel::kMinOpset) + ", " +
                                                      std::to_string(CompiledModel::kMaxOpset) + "]");
  return Status::Ok();
}

Status add_initializer(GraphBuilder& g, const onnx::TensorProto& t) {
  const std::string where = "initializer '" + t.name() + "'";
  const Shape shape(t.dims().begin(), t.dims().end());
  AGV_ASSIGN_OR_RETURN(std::vector<float> data, g.tensor_data(t, shape, where));
  return g.add_constant(t.name(), shape, std::move(data), where).status();
}

Status add_graph_input(GraphBuilder& g, const onnx::ValueInfoProto& in) {
  if (g.find(in.name())) return Status::Ok();  // IR < 4 lists initializers as inputs too
  const std::string where = "graph input '" + in.name() + "'";
  if (!in.type().has_tensor_type()) return fail(StatusCode::unsupported, where, "is not a tensor");
  const auto& tt = in.type().tensor_type();
  if (tt.elem_type() != onnx::TensorProto::FLOAT)
    return fail(StatusCode::unsupported, where, "has element type " + std::to_string(tt.elem_type()) + " (only float32)");
  if (!tt.has_shape()) return fail(StatusCode::unsupported, where, "has no shape");
  Shape shape;
  std::vector<std::string> names;
  const LoadOptions& opts = g.options();
  for (const auto& d : tt.shape().dim()) {
    names.push_back(d.has_dim_value() ? std::string() : d.dim_param());
    const auto bound = opts.dims.find(d.dim_param());
    shape.push_back(d.has_dim_value() ? d.dim_value() : bound != opts.dims.end() ? bound->second : opts.symbolic_dim);
  }
  AGV_ASSIGN_OR_RETURN(const int id, g.add_value(in.name(), shape, ValueKind::input, where));
  Plan& plan = g.plan();
  plan.values[id].index = static_cast<std::int64_t>(plan.input_ids.size());
  plan.input_ids.push_back(id);
  plan.inputs.push_back({in.name(), plan.values[id].shape, std::move(names)});
  return Status::Ok();
}

Status add_node(GraphBuilder& g, const onnx::NodeProto& node, int index) {
  const NodeCompiler c(g, node, "node " + std::to_string(index) + " '" + node.name() + "' (" + node.op_type() + ")");
  if (!node.domain().empty() && node.domain() != "ai.onnx")
    return c.fail(StatusCode::unsupported, "operator domain '" + node.domain() + "'");
  g.plan().operators.push_back(node.op_type());
  const OperatorDef* op = find_operator(node.op_type());
  if (!op) return c.fail(StatusCode::unsupported, "unsupported operator '" + node.op_type() + "'");
  return op->compile(c);
}

// A graph output must compute the shape it declares (a named, symbolic
// dimension matches any size): a model that says [1, 5] and computes [1, 4]
// is refused, not trusted.
Status check_declared_shape(const onnx::ValueInfoProto& out, const Shape& computed) {
  if (!out.type().has_tensor_type() || !out.type().tensor_type().has_shape()) return Status::Ok();
  const auto& dims = out.type().tensor_type().shape().dim();
  bool same = dims.size() == static_cast<int>(computed.size());
  for (int i = 0; same && i < dims.size(); ++i) same = !dims[i].has_dim_value() || dims[i].dim_value() == computed[i];
  if (same) return Status::Ok();
  Shape declared;
  for (const auto& d : dims) declared.push_back(d.has_dim_value() ? d.dim_value() : -1);
  return fail(StatusCode::mismatch, "graph output '" + out.name() + "'",
              "declares shape " + shape_str(declared) + " but computes " + shape_str(computed));
}

// Folds an activation that directly follows a folded Gemm, and is the only
// reader of its output, into the Gemm: one pass over the data fewer.
void fuse_activations(Plan& plan) {
  std::vector<int> readers(plan.values.size(), 0);
  for (const Step& s : plan.steps)
    for (int id : s.inputs)
      if (id >= 0) ++readers[id];
  for (int id : plan.output_ids) ++readers[id];
  std::vector<Step> fused;
  for (Step& s : plan.steps) {
    const auto* act = std::get_if<ActivationParams>(&s.params);
    if (act && act->act != Activation::none && s.kernel == run_activation && !fused.empty()) {
      Step& prev = fused.back();
      auto* gemm = std::get_if<GemmParams>(&prev.params);
      if (gemm && gemm->folded && gemm->fused.act == Activation::none && prev.output == s.inputs[0] && readers[prev.output] == 1) {
        gemm->fused = *act;
        prev.output = s.output;
        continue;
      }
    }
    fused.push_back(std::move(s));
  }
  plan.steps = std::move(fused);
}

Result<std::unique_ptr<Plan>, ModelError> compile(const onnx::ModelProto& model, const LoadOptions& opts) {
  auto plan = std::make_unique<Plan>();
  GraphBuilder g(*plan, opts);
  auto build = [&]() -> Status {
    AGV_RETURN_IF_ERROR(check_header(model, *plan));
    const onnx::GraphProto& graph = model.graph();
    if (graph.node_size() > opts.max_nodes)
      return fail(StatusCode::out_of_range, "graph", std::to_string(graph.node_size()) + " nodes exceed the limit");
    for (const auto& init : graph.initializer()) AGV_RETURN_IF_ERROR(add_initializer(g, init));
    // The digest covers the initializers in file order, before any node adds
    // constants: what an exporter wrote is what it can hash.
    plan->parameter_digest = kFnv1aOffset;
    for (const std::vector<float>& c : plan->constants) plan->parameter_digest = fnv1a64(std::span<const float>(c), plan->parameter_digest);
    for (const auto& in : graph.input()) AGV_RETURN_IF_ERROR(add_graph_input(g, in));
    for (int i = 0; i < graph.node_size(); ++i) AGV_RETURN_IF_ERROR(add_node(g, graph.node(i), i));
    for (const auto& out : graph.output()) {
      const int* id = g.find(out.name());
      if (!id) return fail(StatusCode::invalid_argument, "graph output '" + out.name() + "'", "is never produced");
      AGV_RETURN_IF_ERROR(check_declared_shape(out, plan->values[*id].shape));
      plan->output_ids.push_back(*id);
      plan->outputs.push_back({out.name(), plan->values[*id].shape, {}});
    }
    if (plan->outputs.empty()) return fail(StatusCode::invalid_argument, "graph", "has no outputs");
    return Status::Ok();
  };
  if (Status s = build(); !s.ok())
    return ModelError(std::move(s), g.non_finite() ? ModelFault::non_finite_weights : ModelFault::invalid_model);
  fuse_activations(*plan);
  for (const auto& p : model.metadata_props()) plan->metadata[p.key()] = p.value();
  plan->ir_version = model.ir_version();
  return plan;
}

}  // namespace
}  // namespace onnx_rt

CompiledModel::CompiledModel(std::unique_ptr<onnx_rt::Plan> plan) : plan_(std::move(plan)) {}
CompiledModel::~CompiledModel() = default;

const std::vector<TensorInfo>& CompiledModel::inputs() const { return plan_->inputs; }
const std::vector<TensorInfo>& CompiledModel::outputs() const { return plan_->outputs; }
const std::vector<std::string>& CompiledModel::operators() const { return plan_->operators; }
std::int64_t CompiledModel::parameter_count() const { return plan_->parameters; }
std::uint64_t CompiledModel::parameter_digest() const { return plan_->parameter_digest; }
float CompiledModel::max_abs_parameter() const {
  float m = 0.0f;
  for (const std::vector<float>& c : plan_->constants)
    for (float x : c) m = std::max(m, std::abs(x));
  return m;
}
const std::map<std::string, std::string>& CompiledModel::metadata() const { return plan_->metadata; }
std::int64_t CompiledModel::ir_version() const { return plan_->ir_version; }
std::int64_t CompiledModel::opset() const { return plan_->opset; }

ModelResult CompiledModel::load_bytes(std::span<const std::uint8_t> bytes, const LoadOptions& opts) {
  if (bytes.empty()) return Status{StatusCode::parse_error, "model: empty input"};
  if (bytes.size() > opts.max_model_bytes)
    return Status{StatusCode::out_of_range, "model: " + std::to_string(bytes.size()) + " bytes exceed the limit of " +
                                                std::to_string(opts.max_model_bytes)};
  onnx::ModelProto proto;
  if (!proto.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
    return Status{StatusCode::parse_error, "model: not an ONNX model (protobuf parse failed; truncated or other bytes)"};
  auto plan = onnx_rt::compile(proto, opts);
  if (!plan.ok()) return plan.error();
  return std::shared_ptr<const CompiledModel>(new CompiledModel(std::move(plan).value()));
}

ModelResult CompiledModel::load_file(const std::string& path, const LoadOptions& opts) {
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
  if (!model.ok()) return ModelError({model.error().code(), path + ": " + model.error().message()}, model.error().fault);
  return model;
}

}  // namespace agv
