#pragma once
// The virtual tentacle family of the paper's eq. (2).
//
// Reading (DESIGN.md, "The paper, made precise"): n is odd, the middle tentacle
// k = (n-1)/2 is straight, the left side k = 0..(n-3)/2 has radius
// r_k = rho^k * R_min, and the right side mirrors it: r_k = -rho^(n-1-k) * R_min
// for k = (n+1)/2..n-1. The printed exponent "k-7" is the n = 15 case of
// n-1-k only up to the mirror; we use the symmetric family so that curvature
// 1/r_k is strictly decreasing in k (tightest left first, tightest right last).
// Positive radius / curvature = left turn.
#include <cmath>
#include <limits>

#include "agv/status.hpp"

namespace agv {

struct TentacleFamily {
  double r_min = 0.5;  // R_min [m]: tightest turn radius
  double rho = 1.5;    // growth factor between neighbouring radii (> 1)
  int n = 15;          // tentacle count, odd, >= 3

  Status validate() const;
  int middle() const { return (n - 1) / 2; }

  // Signed radius r_k of eq. (2); +inf for the straight tentacle.
  double radius(int k) const {
    if (k == middle()) return std::numeric_limits<double>::infinity();
    if (k < middle()) return std::pow(rho, k) * r_min;
    return -std::pow(rho, n - 1 - k) * r_min;
  }
  // Signed curvature 1/r_k [1/m]; 0 for the straight tentacle.
  double curvature(int k) const {
    return k == middle() ? 0.0 : 1.0 / radius(k);
  }
};

}  // namespace agv
