#pragma once
// The golden set an exported actor carries for its self-test: states, and the
// network's outputs for them before the final squashing (pre-tanh logits).
// The states are chosen so that every hidden unit is active (non-zero after
// its ReLU) for at least one of them: a weight on a unit that no golden state
// reaches is a weight no self-test checks (the first exporter stored one
// state, for which 90 of 128 first-layer units were off).
#include <Eigen/Core>
#include <vector>

#include "nn/dense_layer.hpp"

namespace agv::exporter {

struct GoldenSet {
  Eigen::MatrixXf states;  // state size x N, one state per column
  Eigen::MatrixXf logits;  // output size x N, nn::forward(..., squash_last = false)
  int units = 0;           // hidden units of the network
  int uncovered = 0;       // hidden units no candidate activates (dead units)
};

inline constexpr int kMaxGoldenPairs = 64, kMinGoldenPairs = 8;

// Greedy cover over `candidates` (state size x M, e.g. states from the replay
// buffer) and a fixed set of synthetic states, at most kMaxGoldenPairs and at
// least kMinGoldenPairs. Deterministic in its inputs.
GoldenSet select_golden_set(const std::vector<nn::DenseLayer>& layers, const Eigen::MatrixXf& candidates);

}  // namespace agv::exporter
