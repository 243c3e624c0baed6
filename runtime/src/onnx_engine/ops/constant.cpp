// Constant: a tensor, a float or a list of floats, folded into the plan's
// constants (no step at run time).
#include "onnx_engine/graph_builder.hpp"

namespace agv::onnx_rt {

Status compile_constant(const NodeCompiler& c) {
  AGV_RETURN_IF_ERROR(c.allow_attributes({"value", "value_float", "value_floats"}));
  if (c.node().output_size() != 1) return c.fail(StatusCode::invalid_argument, "needs exactly one output");
  Shape shape;
  std::vector<float> data;
  if (const auto* v = c.attribute("value")) {
    if (v->type() != onnx::AttributeProto::TENSOR) return c.fail(StatusCode::invalid_argument, "'value' must be a tensor");
    shape.assign(v->t().dims().begin(), v->t().dims().end());
    AGV_ASSIGN_OR_RETURN(data, c.tensor_data(v->t(), shape));
  } else if (const auto* f = c.attribute("value_float")) {
    data = {f->f()};
  } else if (const auto* fs = c.attribute("value_floats")) {
    data.assign(fs->floats().begin(), fs->floats().end());
    shape = {static_cast<std::int64_t>(data.size())};
  } else {
    return c.fail(StatusCode::unsupported, "needs a float 'value', 'value_float' or 'value_floats'");
  }
  return c.finish_constant(std::move(shape), std::move(data));
}

}  // namespace agv::onnx_rt
