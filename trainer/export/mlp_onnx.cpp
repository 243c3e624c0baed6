#include "export/mlp_onnx.hpp"

#include <onnx/onnx_pb.h>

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

void set_io(onnx::ValueInfoProto* v, const std::string& name, std::int64_t width) {
  v->set_name(name);
  auto* tt = v->mutable_type()->mutable_tensor_type();
  tt->set_elem_type(onnx::TensorProto::FLOAT);
  tt->mutable_shape()->add_dim()->set_dim_value(1);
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

}  // namespace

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
    // Row-major out x in, as ONNX stores it.
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> W = L.weight;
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
  set_io(g->add_input(), m.input_name, m.layers.front().weight.cols());
  set_io(g->add_output(), m.output_name, m.layers.back().weight.rows());
  std::string bytes;
  if (!model.SerializeToString(&bytes)) return Status{StatusCode::internal, "could not serialize the model"};
  return bytes;
}

}  // namespace agv::exporter
