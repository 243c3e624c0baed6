#include "sim/path_smoother.hpp"

#include <cmath>
#include <string>

#include "sim/cholmod_handle.hpp"

namespace agv::sim {

Result<std::vector<Vec2>> smooth_path(std::span<const Vec2> points, const SmootherConfig& cfg) {
  const std::size_t n = points.size();
  if (n < 3) return std::vector<Vec2>(points.begin(), points.end());
  if (!(cfg.length >= 0) || !std::isfinite(cfg.length) || !(cfg.end_weight > 0))
    return Status{StatusCode::invalid_argument, "smoother needs a finite length >= 0 and end_weight > 0"};
  double spacing = 0.0;
  for (std::size_t i = 1; i < n; ++i) spacing += norm(points[i] - points[i - 1]);
  spacing /= static_cast<double>(n - 1);
  if (!(spacing > 0)) return Status{StatusCode::invalid_argument, "smoother needs distinct points"};
  const double lambda = std::pow(cfg.length / spacing, 4.0);

  CholmodCommon common;
  cholmod_common* cc = common.get();
  // Upper triangle of A = W + lambda D^T D; each row of D is (1, -2, 1) at i-1, i, i+1.
  CholmodPtr<cholmod_triplet> t(cholmod_allocate_triplet(n, n, n + 6 * (n - 2), 1, CHOLMOD_REAL, cc), {cc});
  if (!t) return Status{StatusCode::internal, "CHOLMOD could not allocate the triplet matrix"};
  auto* ti = static_cast<int*>(t->i);
  auto* tj = static_cast<int*>(t->j);
  auto* tx = static_cast<double*>(t->x);
  auto add = [&](std::size_t r, std::size_t c, double v) {
    if (r > c) std::swap(r, c);
    ti[t->nnz] = static_cast<int>(r);
    tj[t->nnz] = static_cast<int>(c);
    tx[t->nnz] = v;
    ++t->nnz;
  };
  for (std::size_t i = 0; i < n; ++i) add(i, i, (i == 0 || i + 1 == n) ? cfg.end_weight : 1.0);
  const double coef[3] = {1.0, -2.0, 1.0};
  for (std::size_t row = 1; row + 1 < n; ++row) {
    // lambda * d d^T for d = row's stencil; keep the upper triangle (a <= b).
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) add(row - 1 + a, row - 1 + b, lambda * coef[a] * coef[b]);
  }
  CholmodPtr<cholmod_sparse> A(cholmod_triplet_to_sparse(t.get(), t->nnz, cc), {cc});
  CholmodPtr<cholmod_dense> B(cholmod_allocate_dense(n, 2, n, CHOLMOD_REAL, cc), {cc});
  if (!A || !B) return Status{StatusCode::internal, "CHOLMOD could not allocate the system"};
  auto* bx = static_cast<double*>(B->x);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = (i == 0 || i + 1 == n) ? cfg.end_weight : 1.0;
    bx[i] = w * points[i].x;
    bx[n + i] = w * points[i].y;
  }
  CholmodPtr<cholmod_factor> L(cholmod_analyze(A.get(), cc), {cc});
  if (!L || !cholmod_factorize(A.get(), L.get(), cc) || cc->status != CHOLMOD_OK)
    return Status{StatusCode::internal, "CHOLMOD factorization failed (status " + std::to_string(cc->status) + ")"};
  CholmodPtr<cholmod_dense> X(cholmod_solve(CHOLMOD_A, L.get(), B.get(), cc), {cc});
  if (!X) return Status{StatusCode::internal, "CHOLMOD solve failed"};
  const auto* xx = static_cast<const double*>(X->x);
  std::vector<Vec2> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = {xx[i], xx[n + i]};
  return out;
}

std::vector<double> discrete_curvature(std::span<const Vec2> p) {
  std::vector<double> k;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Vec2 a = p[i] - p[i - 1], b = p[i + 1] - p[i];
    const double turn = std::atan2(cross(a, b), dot(a, b));
    k.push_back(turn / (0.5 * (norm(a) + norm(b))));
  }
  return k;
}

}  // namespace agv::sim
