#include "export/golden_set.hpp"

#include <cmath>

namespace agv::exporter {
namespace {

// Synthetic states in [0, 1] (the range of every feature of the state spec),
// a low-discrepancy sequence: fixed, so an export repeats bit for bit.
Eigen::MatrixXf synthetic_states(int size, int count) {
  Eigen::MatrixXf s(size, count);
  for (int j = 0; j < count; ++j)
    for (int i = 0; i < size; ++i) s(i, j) = static_cast<float>(0.5 + 0.5 * std::sin(1.7 * i + 0.3 + 2.39996 * j * (i % 7 + 1)));
  return s;
}

// Which hidden units a state activates: one column per hidden unit, all
// layers but the last. A unit without ReLU (tanh, sigmoid, leaky) always
// passes its input on, so it is active for every state.
std::vector<bool> active_units(const std::vector<nn::DenseLayer>& layers, const Eigen::VectorXf& x) {
  std::vector<bool> active;
  Eigen::VectorXf h = x;
  for (std::size_t l = 0; l + 1 < layers.size(); ++l) {
    h = layers[l].weight * h + layers[l].bias;
    nn::activate(layers[l].activation, h);
    const bool relu = layers[l].activation == nn::Activation::relu;
    for (int u = 0; u < h.size(); ++u) active.push_back(!relu || h(u) > 0.0f);
  }
  return active;
}

}  // namespace

GoldenSet select_golden_set(const std::vector<nn::DenseLayer>& layers, const Eigen::MatrixXf& candidates) {
  const int size = static_cast<int>(layers.front().weight.cols());
  Eigen::MatrixXf pool(size, candidates.cols() + 256);
  if (candidates.rows() == size) pool.leftCols(candidates.cols()) = candidates;
  else pool.conservativeResize(size, 256);
  pool.rightCols(256) = synthetic_states(size, 256);

  std::vector<std::vector<bool>> act;
  for (int j = 0; j < pool.cols(); ++j) act.push_back(active_units(layers, pool.col(j)));
  const std::size_t units = act.front().size();
  std::vector<bool> covered(units, false), taken(pool.cols(), false);
  std::vector<int> chosen;
  while (static_cast<int>(chosen.size()) < kMaxGoldenPairs) {
    int best = -1;
    std::size_t best_gain = 0;
    for (int j = 0; j < pool.cols(); ++j) {
      if (taken[j]) continue;
      std::size_t gain = 0;
      for (std::size_t u = 0; u < units; ++u) gain += act[j][u] && !covered[u];
      if (gain > best_gain) best = j, best_gain = gain;
    }
    if (best < 0) break;  // nothing left to cover
    taken[best] = true;
    chosen.push_back(best);
    for (std::size_t u = 0; u < units; ++u) covered[u] = covered[u] || act[best][u];
  }
  // At least kMinGoldenPairs, spread over the pool, so the output layer is
  // checked at several points even for a network one state covers.
  for (int j = 0; j < pool.cols() && static_cast<int>(chosen.size()) < kMinGoldenPairs; j += std::max<int>(1, pool.cols() / kMinGoldenPairs))
    if (!taken[j]) taken[j] = true, chosen.push_back(j);

  GoldenSet g;
  g.states.resize(size, static_cast<Eigen::Index>(chosen.size()));
  g.logits.resize(layers.back().weight.rows(), static_cast<Eigen::Index>(chosen.size()));
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    g.states.col(k) = pool.col(chosen[k]);
    g.logits.col(k) = nn::forward(layers, pool.col(chosen[k]), false);
  }
  g.units = static_cast<int>(units);
  for (bool c : covered) g.uncovered += !c;
  return g;
}

}  // namespace agv::exporter
