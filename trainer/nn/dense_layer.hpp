#pragma once
// A dense network as a value: the layers the learner trains, the exporter
// writes as ONNX and the golden pair is computed from. The bottom room of the
// trainer: learning and export both speak it, neither owns it.
#include <Eigen/Core>
#include <vector>

namespace agv::nn {

enum class Activation { none, relu, tanh, sigmoid, leaky_relu };

struct DenseLayer {
  Eigen::MatrixXf weight;  // out x in
  Eigen::VectorXf bias;    // out
  Activation activation = Activation::relu;
};

// Applies `a` elementwise, in place (one definition for the learner's batched
// forward and the reference forward below). LeakyRelu's slope is ONNX's 0.01.
template <typename Derived>
void activate(Activation a, Eigen::MatrixBase<Derived>& z) {
  switch (a) {
    case Activation::relu: z = z.cwiseMax(0.0f); break;
    case Activation::tanh: z = z.array().tanh().matrix(); break;
    case Activation::sigmoid: z = (1.0f / (1.0f + (-z.array()).exp())).matrix(); break;
    case Activation::leaky_relu: z = (z.array() >= 0.0f).select(z.array(), 0.01f * z.array()).matrix(); break;
    case Activation::none: break;
  }
}

inline bool squashes(Activation a) { return a == Activation::tanh || a == Activation::sigmoid; }

// The reference forward pass of one state (float, Eigen): what golden outputs
// are computed with. `squash_last` false leaves out a final tanh or sigmoid,
// as the runtime's Session::run_unsquashed does (the self-test's logits).
inline Eigen::VectorXf forward(const std::vector<DenseLayer>& layers, const Eigen::VectorXf& x, bool squash_last = true) {
  Eigen::VectorXf h = x;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const DenseLayer& L = layers[i];
    h = L.weight * h + L.bias;
    if (squash_last || i + 1 < layers.size() || !squashes(L.activation)) activate(L.activation, h);
  }
  return h;
}

}  // namespace agv::nn
