#pragma once
// Global path smoothing as sparse least squares, solved with SuiteSparse
// CHOLMOD. For the densified points q_i we find p_i minimizing
//
//   sum_i w_i |p_i - q_i|^2  +  lambda * sum_i |p_{i-1} - 2 p_i + p_{i+1}|^2
//
// (fidelity plus a discrete curvature penalty), with the end points pinned by
// a large weight. The normal equations (W + lambda D^T D) P = W Q are a banded
// SPD system, factored once (supernodal Cholesky) and solved for x and y.
//
// lambda is set from a length: the penalty smooths over about `length`
// metres when lambda = (length / h)^4 for point spacing h, so the result does
// not depend on how densely the path was sampled.
#include <span>
#include <vector>

#include "agv/status.hpp"
#include "agv/vec2.hpp"

namespace agv::sim {

struct SmootherConfig {
  double length = 0.25;     // smoothing length [m]; 0 disables smoothing
  double end_weight = 1e6;  // pins the first and last point
};

Result<std::vector<Vec2>> smooth_path(std::span<const Vec2> points, const SmootherConfig& cfg = {});

// Discrete curvature at interior points (turning angle / mean segment length),
// used to report and test the smoother's effect.
std::vector<double> discrete_curvature(std::span<const Vec2> points);

}  // namespace agv::sim
