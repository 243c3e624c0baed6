// Relu, LeakyRelu, Tanh, Sigmoid and Identity: one elementwise kernel, also
// applied by a Gemm that has one of them fused into it.
#include <cstring>

#include "onnx_engine/graph_builder.hpp"

namespace agv::onnx_rt {

void apply_activation(const ActivationParams& a, Eigen::Map<Eigen::ArrayXf> y) {
  switch (a.act) {
    case Activation::relu: y = y.max(0.0f); break;
    case Activation::leaky_relu: y = (y >= 0.0f).select(y, a.alpha * y); break;
    case Activation::tanh: y = y.tanh(); break;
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
