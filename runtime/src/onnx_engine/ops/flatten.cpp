// Flatten: (d0 .. d_axis-1) x (d_axis .. d_r-1); the data is copied as it is.
#include "onnx_engine/graph_builder.hpp"

namespace agv::onnx_rt {

Status compile_flatten(const NodeCompiler& c) {
  AGV_RETURN_IF_ERROR(c.allow_attributes({"axis"}));
  AGV_ASSIGN_OR_RETURN(const int x, c.input(0));
  AGV_ASSIGN_OR_RETURN(const std::int64_t axis, c.int_attr("axis", 1));
  const Shape& sx = c.shape(x);
  const std::int64_t r = static_cast<std::int64_t>(sx.size());
  const std::int64_t ax = axis < 0 ? axis + r : axis;
  if (ax < 0 || ax > r) return c.fail(StatusCode::invalid_argument, "axis " + std::to_string(axis) + " out of range for rank " + std::to_string(r));
  std::int64_t outer = 1, inner = 1;
  for (std::int64_t i = 0; i < r; ++i) (i < ax ? outer : inner) *= sx[i];
  return c.finish(run_activation, ActivationParams{}, {x}, {outer, inner});  // Activation::none: a copy
}

}  // namespace agv::onnx_rt
