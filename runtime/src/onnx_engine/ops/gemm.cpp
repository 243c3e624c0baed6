// Gemm: Y = alpha op(A) op(B) + beta C, C broadcast unidirectionally to
// (M, N). The actor's layers (constant B and C) are folded at load into a
// weight matrix and a bias, and run as one matrix-vector product for one row.
#include "onnx_engine/graph_builder.hpp"

namespace agv::onnx_rt {
namespace {

using ColMatrix = Eigen::Map<Eigen::MatrixXf>;
using ConstColMatrix = Eigen::Map<const Eigen::MatrixXf>;

// Row-major Y (M x N) is column-major Y^T (N x M): every product below is
// written for the transposes, Y^T = op(B)^T op(A)^T.
void run_folded(const GemmParams& p, const float* A, float* Y) {
  ColMatrix Yt(Y, p.N, p.M);
  if (p.use_matvec) {
    p.matvec.run(A, Y);
    return apply_activation(p.fused, Eigen::Map<Eigen::ArrayXf>(Y, p.N));
  }
  if (p.M == 1) {  // the actor's case: a matrix-vector product, typed as one
    Eigen::Map<Eigen::VectorXf> y(Y, p.N);
    y.noalias() = p.W * Eigen::Map<const Eigen::VectorXf>(A, p.K);
  } else if (p.trans_a) {
    Yt.noalias() = p.W * ConstColMatrix(A, p.M, p.K).transpose();
  } else {
    Yt.noalias() = p.W * ConstColMatrix(A, p.K, p.M);
  }
  if (p.b.size() > 0) Yt.colwise() += p.b;
  apply_activation(p.fused, Eigen::Map<Eigen::ArrayXf>(Y, p.M * p.N));
}

void run_general(const GemmParams& p, const float* A, const float* B, const float* C, float* Y) {
  ColMatrix Yt(Y, p.N, p.M);
  // op(A)^T (K x M) and op(B)^T (N x K) as views of the row-major data.
  const ConstColMatrix a_view(A, p.trans_a ? p.M : p.K, p.trans_a ? p.K : p.M);
  const ConstColMatrix b_view(B, p.trans_b ? p.K : p.N, p.trans_b ? p.N : p.K);
  if (!p.trans_a && !p.trans_b) Yt.noalias() = p.alpha * (b_view * a_view);
  else if (!p.trans_a) Yt.noalias() = p.alpha * (b_view.transpose() * a_view);
  else if (!p.trans_b) Yt.noalias() = p.alpha * (b_view * a_view.transpose());
  else Yt.noalias() = p.alpha * (b_view.transpose() * a_view.transpose());
  if (C)
    for (std::int64_t m = 0; m < p.M; ++m)
      for (std::int64_t n = 0; n < p.N; ++n) Y[m * p.N + n] += p.beta * C[m * p.c_row_stride + n * p.c_col_stride];
}

void run_gemm(const Plan&, const Step& s, const std::vector<float*>& v) {
  const GemmParams& p = std::get<GemmParams>(s.params);
  if (p.folded) return run_folded(p, v[s.inputs[0]], v[s.output]);
  run_general(p, v[s.inputs[0]], v[s.inputs[1]], s.inputs[2] >= 0 ? v[s.inputs[2]] : nullptr, v[s.output]);
}

}  // namespace

Status compile_gemm(const NodeCompiler& c) {
  AGV_RETURN_IF_ERROR(c.allow_attributes({"alpha", "beta", "transA", "transB", "broadcast"}));
  AGV_ASSIGN_OR_RETURN(const int a, c.input(0));
  AGV_ASSIGN_OR_RETURN(const int b, c.input(1));
  AGV_ASSIGN_OR_RETURN(const int bias, c.input(2, true));
  GemmParams p;
  AGV_ASSIGN_OR_RETURN(p.alpha, c.float_attr("alpha", 1.0f));
  AGV_ASSIGN_OR_RETURN(p.beta, c.float_attr("beta", 1.0f));
  AGV_ASSIGN_OR_RETURN(const std::int64_t ta, c.int_attr("transA", 0));
  AGV_ASSIGN_OR_RETURN(const std::int64_t tb, c.int_attr("transB", 0));
  const Shape &sa = c.shape(a), &sb = c.shape(b);
  if (sa.size() != 2 || sb.size() != 2)
    return c.fail(StatusCode::invalid_argument, "A and B must be 2-D, got " + shape_str(sa) + " and " + shape_str(sb));
  p.trans_a = ta != 0, p.trans_b = tb != 0;
  p.M = p.trans_a ? sa[1] : sa[0];
  p.K = p.trans_a ? sa[0] : sa[1];
  const std::int64_t kb = p.trans_b ? sb[1] : sb[0];
  p.N = p.trans_b ? sb[0] : sb[1];
  if (kb != p.K) return c.fail(StatusCode::mismatch, "inner dimensions differ: A " + shape_str(sa) + ", B " + shape_str(sb));
  if (bias >= 0) {
    Shape sc = c.shape(bias);
    while (sc.size() < 2) sc.insert(sc.begin(), 1);
    if (sc.size() != 2 || (sc[0] != 1 && sc[0] != p.M) || (sc[1] != 1 && sc[1] != p.N))
      return c.fail(StatusCode::mismatch, "C of shape " + shape_str(c.shape(bias)) + " does not broadcast to [" + std::to_string(p.M) +
                                              ", " + std::to_string(p.N) + "]");
    p.c_row_stride = sc[0] == 1 ? 0 : sc[1];
    p.c_col_stride = sc[1] == 1 ? 0 : 1;
  }
  // Constant B (and C varying only along N) are folded into W = alpha op(B)^T
  // and b = beta C, once.
  const bool b_const = c.value(b).kind == ValueKind::constant;
  const bool c_foldable = bias < 0 || (c.value(bias).kind == ValueKind::constant && p.c_row_stride == 0);
  if (b_const && c_foldable) {
    const std::vector<float>& B = c.constant(b);
    p.W.resize(p.N, p.K);
    for (std::int64_t n = 0; n < p.N; ++n)
      for (std::int64_t k = 0; k < p.K; ++k) p.W(n, k) = p.alpha * (p.trans_b ? B[n * p.K + k] : B[k * p.N + n]);
    if (bias >= 0) {
      const std::vector<float>& C = c.constant(bias);
      p.b.resize(p.N);
      for (std::int64_t n = 0; n < p.N; ++n) p.b(n) = p.beta * C[n * p.c_col_stride];
    }
    p.folded = true;
    if (p.M == 1) {  // one state per run: the packed kernel of this CPU
      AGV_ASSIGN_OR_RETURN(const CpuIsa isa, matvec_isa(c.options().kernels));
      p.matvec = pack_matvec(p.W, p.b, isa);
      p.use_matvec = true;
    }
  }
  const Shape out{p.M, p.N};
  return c.finish(run_gemm, std::move(p), {a, b, bias}, out);
}

}  // namespace agv::onnx_rt
