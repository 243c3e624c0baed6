#include "export/mlp_onnx.hpp"

#include <onnx/onnx_pb.h>

#include <cstring>
#include <optional>

#include "agv/fnv1a.hpp"

namespace agv::exporter {
namespace {

void add_initializer(onnx::GraphProto& g, const std::string& name, const float* data, std::vector<std::int64_t> dims) {
  onnx::TensorProto* t = g.add_initializer();
  t->set_name(name);
  t->set_data_type(onnx::TensorProto::FLOAT);
  std::int64_t n = 1;
  for (std::int64_t d : dims) t->add_dims(d), n *= d;
  t->set_raw_data(std::string(reinterpret_cast<const char*>(data), static_cast<std::size_t>(n) * sizeof(float)));
}

void set_io(onnx::ValueInfoProto* v, const std::string& name, std::int64_t width, const std::string& batch_dim) {
  v->set_name(name);
  auto* tt = v->mutable_type()->mutable_tensor_type();
  tt->set_elem_type(onnx::TensorProto::FLOAT);
  auto* batch = tt->mutable_shape()->add_dim();
  if (batch_dim.empty()) batch->set_dim_value(1);
  else batch->set_dim_param(batch_dim);
  tt->mutable_shape()->add_dim()->set_dim_value(width);
}

const char* op_of(Activation a) {
  switch (a) {
    case Activation::relu: return "Relu";
    case Activation::tanh: return "Tanh";
    case Activation::sigmoid: return "Sigmoid";
    case Activation::leaky_relu: return "LeakyRelu";
    case Activation::none: return nullptr;
  }
  return nullptr;
}

// Row-major out x in, as ONNX stores it.
using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

std::uint64_t parameter_digest(const std::vector<DenseLayer>& layers) {
  std::uint64_t h = kFnv1aOffset;
  for (const DenseLayer& L : layers) {
    const RowMajor W = L.weight;
    h = fnv1a64(std::span<const float>(W.data(), static_cast<std::size_t>(W.size())), h);
    h = fnv1a64(std::span<const float>(L.bias.data(), static_cast<std::size_t>(L.bias.size())), h);
  }
  return h;
}

Result<std::string> mlp_to_onnx(const MlpModel& m) {
  if (m.layers.empty()) return Status{StatusCode::invalid_argument, "an MLP needs at least one layer"};
  onnx::ModelProto model;
  model.set_ir_version(8);
  model.set_producer_name("agv-tentacle");
  model.set_producer_version("0.1");
  auto* opset = model.add_opset_import();
  opset->set_domain("");
  opset->set_version(m.opset);
  for (const auto& [k, v] : m.metadata) {
    auto* p = model.add_metadata_props();
    p->set_key(k);
    p->set_value(v);
  }
  onnx::GraphProto* g = model.mutable_graph();
  g->set_name(m.graph_name);
  std::string current = m.input_name;
  for (std::size_t i = 0; i < m.layers.size(); ++i) {
    const DenseLayer& L = m.layers[i];
    if (L.bias.size() != L.weight.rows())
      return Status{StatusCode::invalid_argument, "layer " + std::to_string(i) + ": bias and weight rows differ"};
    if (i > 0 && L.weight.cols() != m.layers[i - 1].weight.rows())
      return Status{StatusCode::invalid_argument, "layer " + std::to_string(i) + " does not chain to the previous one"};
    const std::string w = "fc" + std::to_string(i) + ".weight", b = "fc" + std::to_string(i) + ".bias";
    const RowMajor W = L.weight;
    add_initializer(*g, w, W.data(), {W.rows(), W.cols()});
    add_initializer(*g, b, L.bias.data(), {L.bias.size()});
    const bool last = i + 1 == m.layers.size();
    const char* act = op_of(L.activation);
    const std::string gemm_out = (last && !act) ? m.output_name : "fc" + std::to_string(i) + ".out";
    onnx::NodeProto* n = g->add_node();
    n->set_name("fc" + std::to_string(i));
    n->set_op_type("Gemm");
    n->add_input(current);
    n->add_input(w);
    n->add_input(b);
    n->add_output(gemm_out);
    auto* tb = n->add_attribute();
    tb->set_name("transB");
    tb->set_type(onnx::AttributeProto::INT);
    tb->set_i(1);
    current = gemm_out;
    if (act) {
      const std::string act_out = last ? m.output_name : "act" + std::to_string(i) + ".out";
      onnx::NodeProto* a = g->add_node();
      a->set_name("act" + std::to_string(i));
      a->set_op_type(act);
      a->add_input(current);
      a->add_output(act_out);
      current = act_out;
    }
  }
  set_io(g->add_input(), m.input_name, m.layers.front().weight.cols(), m.batch_dim);
  set_io(g->add_output(), m.output_name, m.layers.back().weight.rows(), m.batch_dim);
  std::string bytes;
  if (!model.SerializeToString(&bytes)) return Status{StatusCode::internal, "could not serialize the model"};
  return bytes;
}

namespace {

Result<Eigen::MatrixXf> initializer(const onnx::GraphProto& g, const std::string& name) {
  for (const onnx::TensorProto& t : g.initializer()) {
    if (t.name() != name) continue;
    if (t.data_type() != onnx::TensorProto::FLOAT || t.dims_size() < 1 || t.dims_size() > 2)
      return Status{StatusCode::unsupported, "initializer '" + name + "' is not a float vector or matrix"};
    const std::int64_t rows = t.dims(0), cols = t.dims_size() == 2 ? t.dims(1) : 1;
    if (rows < 1 || cols < 1 || rows > 65536 || cols > 65536) return Status{StatusCode::out_of_range, "initializer '" + name + "' has an unusable shape"};
    const std::size_t n = static_cast<std::size_t>(rows * cols);
    std::vector<float> data(n);
    if (t.has_raw_data() && t.raw_data().size() == n * sizeof(float)) std::memcpy(data.data(), t.raw_data().data(), n * sizeof(float));
    else if (!t.has_raw_data() && static_cast<std::size_t>(t.float_data_size()) == n) data.assign(t.float_data().begin(), t.float_data().end());
    else return Status{StatusCode::invalid_argument, "initializer '" + name + "' holds the wrong number of floats"};
    return Eigen::MatrixXf(Eigen::Map<const RowMajor>(data.data(), rows, cols));
  }
  return Status{StatusCode::unsupported, "'" + name + "' is not an initializer"};
}

std::optional<Activation> activation_of(const std::string& op) {
  if (op == "Relu") return Activation::relu;
  if (op == "Tanh") return Activation::tanh;
  if (op == "Sigmoid") return Activation::sigmoid;
  if (op == "LeakyRelu") return Activation::leaky_relu;
  return std::nullopt;
}

}  // namespace

Result<MlpModel> mlp_from_onnx(const std::string& bytes) {
  onnx::ModelProto model;
  if (!model.ParseFromString(bytes)) return Status{StatusCode::parse_error, "not an ONNX model"};
  const onnx::GraphProto& g = model.graph();
  if (g.input_size() < 1 || g.output_size() != 1) return Status{StatusCode::unsupported, "an MLP has one input and one output"};
  MlpModel m;
  m.input_name = g.input(0).name();
  m.output_name = g.output(0).name();
  m.graph_name = g.name();
  for (const auto& p : model.metadata_props()) m.metadata[p.key()] = p.value();
  std::string current = m.input_name;
  for (int i = 0; i < g.node_size(); ++i) {
    const onnx::NodeProto& n = g.node(i);
    const std::string where = "node " + std::to_string(i) + " '" + n.name() + "' (" + n.op_type() + ")";
    if (n.input_size() < 1 || n.input(0) != current || n.output_size() != 1)
      return Status{StatusCode::unsupported, where + " does not continue the chain"};
    if (auto act = activation_of(n.op_type())) {
      if (m.layers.empty() || m.layers.back().activation != Activation::none)
        return Status{StatusCode::unsupported, where + " is not right after a Gemm"};
      for (const auto& attr : n.attribute())
        if (attr.name() == "alpha" && std::abs(attr.f() - 0.01f) > 1e-9f) return Status{StatusCode::unsupported, where + ": a slope other than 0.01"};
      m.layers.back().activation = *act;
    } else if (n.op_type() == "Gemm" && n.input_size() == 3) {
      bool trans_b = false;
      for (const auto& attr : n.attribute()) {
        if (attr.name() == "transB") trans_b = attr.i() != 0;
        else if (attr.name() == "transA" && attr.i() != 0) return Status{StatusCode::unsupported, where + ": transA"};
        else if ((attr.name() == "alpha" || attr.name() == "beta") && attr.f() != 1.0f) return Status{StatusCode::unsupported, where + ": alpha or beta other than 1"};
      }
      auto W = initializer(g, n.input(1));
      auto b = initializer(g, n.input(2));
      if (!W.ok()) return Status{W.status().code(), where + ": " + W.status().message()};
      if (!b.ok()) return Status{b.status().code(), where + ": " + b.status().message()};
      DenseLayer L;
      L.weight = trans_b ? *W : Eigen::MatrixXf(W->transpose());
      L.bias = b->reshaped();
      L.activation = Activation::none;
      if (L.bias.size() != L.weight.rows() || (!m.layers.empty() && L.weight.cols() != m.layers.back().weight.rows()))
        return Status{StatusCode::mismatch, where + ": sizes do not chain"};
      m.layers.push_back(std::move(L));
    } else {
      return Status{StatusCode::unsupported, where + " is not a Gemm or an activation"};
    }
    current = n.output(0);
  }
  if (m.layers.empty() || current != m.output_name) return Status{StatusCode::unsupported, "the chain does not end at the graph output"};
  return m;
}

}  // namespace agv::exporter
