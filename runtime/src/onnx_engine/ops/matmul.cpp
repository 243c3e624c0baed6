// MatMul, 2-D only: Y (M x N) = A (M x K) B (K x N).
#include "onnx_engine/graph_builder.hpp"

namespace agv::onnx_rt {
namespace {

void run_matmul(const Plan&, const Step& s, const std::vector<float*>& v) {
  const MatMulParams& p = std::get<MatMulParams>(s.params);
  // Row-major data read as column-major transposes: Y^T = B^T A^T.
  Eigen::Map<Eigen::MatrixXf> Yt(v[s.output], p.N, p.M);
  Yt.noalias() = Eigen::Map<const Eigen::MatrixXf>(v[s.inputs[1]], p.N, p.K) * Eigen::Map<const Eigen::MatrixXf>(v[s.inputs[0]], p.K, p.M);
}

}  // namespace

Status compile_matmul(const NodeCompiler& c) {
  AGV_RETURN_IF_ERROR(c.allow_attributes({}));
  AGV_ASSIGN_OR_RETURN(const int a, c.input(0));
  AGV_ASSIGN_OR_RETURN(const int b, c.input(1));
  const Shape &sa = c.shape(a), &sb = c.shape(b);
  if (sa.size() != 2 || sb.size() != 2)
    return c.fail(StatusCode::unsupported, "only 2-D MatMul is supported, got " + shape_str(sa) + " x " + shape_str(sb));
  if (sa[1] != sb[0]) return c.fail(StatusCode::mismatch, "inner dimensions differ: " + shape_str(sa) + " x " + shape_str(sb));
  const MatMulParams p{sa[0], sb[1], sa[1]};
  return c.finish(run_matmul, p, {a, b}, {p.M, p.N});
}

}  // namespace agv::onnx_rt
