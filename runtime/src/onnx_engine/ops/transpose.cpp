// Transpose by a permutation (default: reversed axes).
#include "onnx_engine/graph_builder.hpp"

namespace agv::onnx_rt {
namespace {

void run_transpose(const Plan& plan, const Step& s, const std::vector<float*>& v) {
  const TransposeParams& p = std::get<TransposeParams>(s.params);
  const float* x = v[s.inputs[0]];
  float* y = v[s.output];
  const int r = static_cast<int>(p.perm.size());
  std::array<std::int64_t, kMaxRank> in_stride{}, out_dims{}, idx{};
  std::int64_t stride = 1;
  for (int d = r - 1; d >= 0; --d) in_stride[d] = stride, stride *= p.in_dims[d];
  for (int d = 0; d < r; ++d) out_dims[d] = p.in_dims[p.perm[d]];
  const std::int64_t size = plan.values[s.output].size;
  for (std::int64_t i = 0; i < size; ++i) {
    std::int64_t src = 0;
    for (int d = 0; d < r; ++d) src += idx[d] * in_stride[p.perm[d]];
    y[i] = x[src];
    for (int d = r - 1; d >= 0; --d) {
      if (++idx[d] < out_dims[d]) break;
      idx[d] = 0;
    }
  }
}

}  // namespace

Status compile_transpose(const NodeCompiler& c) {
  AGV_RETURN_IF_ERROR(c.allow_attributes({"perm"}));
  AGV_ASSIGN_OR_RETURN(const int x, c.input(0));
  const Shape& sx = c.shape(x);
  const std::size_t r = sx.size();
  TransposeParams p;
  p.in_dims = sx;
  if (const auto* a = c.attribute("perm")) {
    p.perm.assign(a->ints().begin(), a->ints().end());
  } else {
    for (std::size_t i = 0; i < r; ++i) p.perm.push_back(static_cast<std::int64_t>(r - 1 - i));
  }
  if (p.perm.size() != r) return c.fail(StatusCode::invalid_argument, "perm has the wrong length");
  std::vector<bool> seen(r, false);
  Shape out(r);
  for (std::size_t i = 0; i < r; ++i) {
    const std::int64_t d = p.perm[i];
    if (d < 0 || d >= static_cast<std::int64_t>(r) || seen[d]) return c.fail(StatusCode::invalid_argument, "perm is not a permutation");
    seen[d] = true;
    out[i] = sx[d];
  }
  return c.finish(run_transpose, std::move(p), {x}, out);
}

}  // namespace agv::onnx_rt
