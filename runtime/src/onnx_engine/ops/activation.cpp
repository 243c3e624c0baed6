// Relu, LeakyRelu, Tanh, Sigmoid and Identity: one elementwise kernel, also
// applied by a Gemm that has one of them fused into it.
#include <cstring>

#include "onnx_engine/graph_builder.hpp"

namespace agv::onnx_rt {

namespace {

// Eigen vectorizes a tanh over a run-time length in whole packets of 8 (AVX)
// and does the rest one element at a time, a function call each: an actor's
// 4 outputs all went that way, 8 % of a small actor's forward. Blocks of 8
// and 4 (Array4f: one SSE packet) first, the same rational approximation.
void tanh_in_place(Eigen::Map<Eigen::ArrayXf> y) {
  Eigen::Index i = 0;
  for (; i + 8 <= y.size(); i += 8) {
    Eigen::Map<Eigen::Array<float, 8, 1>> block(y.data() + i);
    block = block.tanh();
  }
  for (; i + 4 <= y.size(); i += 4) {
    Eigen::Map<Eigen::Array4f> block(y.data() + i);
    block = block.tanh();
  }
  y.tail(y.size() - i) = y.tail(y.size() - i).tanh();
}

}  // namespace

void apply_activation(const ActivationParams& a, Eigen::Map<Eigen::ArrayXf> y) {
  switch (a.act) {
    case Activation::relu: y = y.max(0.0f); break;
    case Activation::leaky_relu: y = (y >= 0.0f).select(y, a.alpha * y); break;
    case Activation::tanh: tanh_in_place(y); break;
    case Activation::sigmoid: y = 1.0f / (1.0f + (-y).exp()); break;
    case Activation::none: break;
  }
}

void run_activation(const Plan& plan, const Step& s, const std::vector<float*>& v) {
  const std::int64_t n = plan.values[s.output].size;
  std::memcpy(v[s.output], v[s.inputs[0]], static_cast<std::size_t>(n) * sizeof(float));
  apply_activation(std::get<ActivationParams>(s.params), Eigen::Map<Eigen::ArrayXf>(v[s.output], n));
}

Status compile_activation(const NodeCompiler& c) {
  const std::string& op = c.node().op_type();
  ActivationParams p;
  if (op == "LeakyRelu") {
    AGV_RETURN_IF_ERROR(c.allow_attributes({"alpha"}));
    AGV_ASSIGN_OR_RETURN(p.alpha, c.float_attr("alpha", 0.01f));
    p.act = Activation::leaky_relu;
  } else {
    AGV_RETURN_IF_ERROR(c.allow_attributes({}));
    p.act = op == "Relu" ? Activation::relu : op == "Tanh" ? Activation::tanh : op == "Sigmoid" ? Activation::sigmoid : Activation::none;
  }
  AGV_ASSIGN_OR_RETURN(const int x, c.input(0));
  return c.finish(run_activation, p, {x}, c.shape(x));
}

}  // namespace agv::onnx_rt
