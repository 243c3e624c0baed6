// Clip: bounds as inputs (opset >= 11) or as attributes (opset < 11).
#include "onnx_engine/graph_builder.hpp"

namespace agv::onnx_rt {
namespace {

void run_clip(const Plan& plan, const Step& s, const std::vector<float*>& v) {
  const ClipParams& p = std::get<ClipParams>(s.params);
  const std::int64_t n = plan.values[s.output].size;
  const float lo = s.inputs[1] >= 0 ? *v[s.inputs[1]] : p.min;
  const float hi = s.inputs[2] >= 0 ? *v[s.inputs[2]] : p.max;
  Eigen::Map<Eigen::ArrayXf>(v[s.output], n) = Eigen::Map<const Eigen::ArrayXf>(v[s.inputs[0]], n).max(lo).min(hi);
}

}  // namespace

Status compile_clip(const NodeCompiler& c) {
  AGV_RETURN_IF_ERROR(c.allow_attributes({"min", "max"}));
  AGV_ASSIGN_OR_RETURN(const int x, c.input(0));
  AGV_ASSIGN_OR_RETURN(const int lo, c.input(1, true));
  AGV_ASSIGN_OR_RETURN(const int hi, c.input(2, true));
  for (int id : {lo, hi})
    if (id >= 0 && c.value(id).size != 1) return c.fail(StatusCode::invalid_argument, "min and max must be scalars");
  ClipParams p;
  AGV_ASSIGN_OR_RETURN(p.min, c.float_attr("min", -INFINITY));
  AGV_ASSIGN_OR_RETURN(p.max, c.float_attr("max", INFINITY));
  return c.finish(run_clip, p, {x, lo, hi}, c.shape(x));
}

}  // namespace agv::onnx_rt
