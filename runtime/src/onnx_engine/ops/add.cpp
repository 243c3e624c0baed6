// Add with multidirectional (numpy) broadcasting.
#include "onnx_engine/graph_builder.hpp"

namespace agv::onnx_rt {
namespace {

void run_add(const Plan& plan, const Step& s, const std::vector<float*>& v) {
  const AddParams& p = std::get<AddParams>(s.params);
  const float* a = v[s.inputs[0]];
  const float* b = v[s.inputs[1]];
  float* y = v[s.output];
  const std::int64_t size = plan.values[s.output].size;
  if (plan.values[s.inputs[0]].size == size && plan.values[s.inputs[1]].size == size) {
    Eigen::Map<Eigen::ArrayXf>(y, size) = Eigen::Map<const Eigen::ArrayXf>(a, size) + Eigen::Map<const Eigen::ArrayXf>(b, size);
    return;
  }
  // General broadcast: walk the output with a multi-index (innermost fastest).
  std::array<std::int64_t, kMaxRank> idx{};
  std::int64_t ia = 0, ib = 0;
  for (std::int64_t i = 0; i < size; ++i) {
    y[i] = a[ia] + b[ib];
    for (int d = p.rank - 1; d >= 0; --d) {
      ia += p.stride_a[d], ib += p.stride_b[d];
      if (++idx[d] < p.out_dims[d]) break;
      ia -= p.stride_a[d] * p.out_dims[d], ib -= p.stride_b[d] * p.out_dims[d];
      idx[d] = 0;
    }
  }
}

}  // namespace

Status compile_add(const NodeCompiler& c) {
  AGV_RETURN_IF_ERROR(c.allow_attributes({}));
  AGV_ASSIGN_OR_RETURN(const int a, c.input(0));
  AGV_ASSIGN_OR_RETURN(const int b, c.input(1));
  const Shape &sa = c.shape(a), &sb = c.shape(b);
  const std::size_t rank = std::max(sa.size(), sb.size());
  Shape out(rank);
  AddParams p;
  p.rank = static_cast<int>(rank);
  std::int64_t stride_a = 1, stride_b = 1;
  for (std::size_t i = rank; i-- > 0;) {
    const std::int64_t da = i + sa.size() >= rank ? sa[i + sa.size() - rank] : 1;
    const std::int64_t db = i + sb.size() >= rank ? sb[i + sb.size() - rank] : 1;
    if (da != db && da != 1 && db != 1) return c.fail(StatusCode::mismatch, "shapes " + shape_str(sa) + " and " + shape_str(sb) + " do not broadcast");
    out[i] = std::max(da, db);
    p.out_dims[i] = out[i];
    p.stride_a[i] = da == 1 ? 0 : stride_a;
    p.stride_b[i] = db == 1 ? 0 : stride_b;
    stride_a *= da, stride_b *= db;
  }
  return c.finish(run_add, p, {a, b}, out);
}

}  // namespace agv::onnx_rt
