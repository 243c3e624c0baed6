// Concat along one axis.
#include <cstring>

#include "onnx_engine/graph_builder.hpp"

namespace agv::onnx_rt {
namespace {

void run_concat(const Plan&, const Step& s, const std::vector<float*>& v) {
  const ConcatParams& p = std::get<ConcatParams>(s.params);
  float* y = v[s.output];
  for (std::int64_t o = 0; o < p.outer; ++o)
    for (std::size_t i = 0; i < s.inputs.size(); ++i) {
      const std::int64_t n = p.inner[i];
      std::memcpy(y, v[s.inputs[i]] + o * n, static_cast<std::size_t>(n) * sizeof(float));
      y += n;
    }
}

}  // namespace

Status compile_concat(const NodeCompiler& c) {
  AGV_RETURN_IF_ERROR(c.allow_attributes({"axis"}));
  AGV_ASSIGN_OR_RETURN(const std::int64_t axis, c.int_attr("axis", 0));
  if (!c.attribute("axis")) return c.fail(StatusCode::invalid_argument, "needs the 'axis' attribute");
  if (c.node().input_size() < 1) return c.fail(StatusCode::invalid_argument, "needs inputs");
  ConcatParams p;
  std::vector<int> inputs;
  Shape out;
  for (int i = 0; i < c.node().input_size(); ++i) {
    AGV_ASSIGN_OR_RETURN(const int x, c.input(i));
    const Shape& sx = c.shape(x);
    const std::int64_t r = static_cast<std::int64_t>(sx.size());
    const std::int64_t ax = axis < 0 ? axis + r : axis;
    if (ax < 0 || ax >= r) return c.fail(StatusCode::invalid_argument, "axis out of range");
    if (i == 0) {
      out = sx;
      out[ax] = 0;
      for (std::int64_t d = 0; d < ax; ++d) p.outer *= sx[d];
    } else {
      for (std::int64_t d = 0; d < r; ++d)
        if (sx.size() != out.size() || (d != ax && sx[d] != out[d]))
          return c.fail(StatusCode::mismatch, "input " + std::to_string(i) + " of shape " + shape_str(sx) + " does not concatenate");
    }
    out[ax] += sx[ax];
    std::int64_t inner = 1;
    for (std::int64_t d = ax; d < r; ++d) inner *= sx[d];
    p.inner.push_back(inner);
    inputs.push_back(x);
  }
  return c.finish(run_concat, std::move(p), std::move(inputs), out);
}

}  // namespace agv::onnx_rt
