#pragma once
// A multilayer perceptron on Eigen with batched forward and backward passes
// (the GEMMs go to the learner's AVX-512 kernels or OpenBLAS, see mlp.cpp).
// Activations are stored column-per-sample (features x batch), so every layer
// is one GEMM: Z = W X + b. Weight init: uniform(+-1/sqrt(fan_in)) for hidden
// layers (PyTorch's nn.Linear default) and uniform(+-3e-3) for the output
// layer, as in the DDPG paper (Lillicrap et al., 2016).
#include <Eigen/Core>
#include <vector>

#include "nn/dense_layer.hpp"
#include "sim/rng.hpp"

namespace agv::learn {

using Matrix = Eigen::MatrixXf;  // column-major
using Vector = Eigen::VectorXf;
using nn::Activation;

struct Layer {
  Matrix W;  // out x in
  Vector b;
  Activation act = Activation::relu;
};

// The precision of the batched products: fp32, or operands rounded to
// bfloat16 with fp32 sums where the CPU has AVX512_BF16 (fp32 elsewhere):
// in every product (bf16) or only in backward()'s (bf16_backward: the
// outputs, so the critic's Q values and targets, stay fp32). Weights,
// gradients and Adam's moments stay fp32 either way.
enum class Products { fp32, bf16, bf16_backward };

struct MlpGrad {
  std::vector<Matrix> dW;
  std::vector<Vector> db;
};

class Mlp {
 public:
  Mlp() = default;
  // sizes = {in, h1, ..., out}; hidden layers use `hidden`, the last `output`.
  Mlp(const std::vector<int>& sizes, Activation hidden, Activation output, sim::Rng& rng);

  int inputs() const { return static_cast<int>(layers_.front().W.cols()); }
  int outputs() const { return static_cast<int>(layers_.back().W.rows()); }
  const std::vector<Layer>& layers() const { return layers_; }
  std::vector<Layer>& layers() { return layers_; }

  // Forward for a batch (inputs x B); keeps what backward() needs.
  const Matrix& forward(const Matrix& x);
  // Forward without keeping anything (targets, acting).
  void predict(const Matrix& x, Matrix& y) const;
  // Backward from dL/dY of the last forward(): writes the parameter
  // gradients into `grad` (if non-null) and dL/dX into `dx` (if non-null),
  // only for input rows from `dx_from` on (the actor needs just the action
  // rows of the critic's input gradient).
  void backward(const Matrix& dy, MlpGrad* grad, Matrix* dx, int dx_from = 0);

  // theta <- tau * other + (1 - tau) * theta (Polyak averaging of targets).
  void soft_update(const Mlp& other, float tau);
  std::vector<nn::DenseLayer> to_dense() const;
  std::size_t parameter_count() const;
  void set_products(Products p) { products_ = p; }
  Products products() const { return products_; }
  bool finite() const;  // every weight and bias

 private:
  std::vector<Layer> layers_;
  Products products_ = Products::fp32;
  const Matrix* input_ = nullptr;  // the last forward()'s input (the caller keeps it alive)
  std::vector<Matrix> outputs_;   // activated output of each layer
  std::vector<Matrix> scratch_;
};

// Adam (Kingma & Ba) over an Mlp's parameters.
struct AdamConfig {
  float lr = 1e-3f, beta1 = 0.9f, beta2 = 0.999f, eps = 1e-8f;
};

class Adam {
 public:
  Adam() = default;
  Adam(const Mlp& net, const AdamConfig& cfg);
  void step(Mlp& net, const MlpGrad& grad);
  long steps() const { return t_; }
  // State access for checkpoints.
  std::vector<Matrix>& m_w() { return mW_; }
  std::vector<Matrix>& v_w() { return vW_; }
  std::vector<Vector>& m_b() { return mb_; }
  std::vector<Vector>& v_b() { return vb_; }
  long& t() { return t_; }

 private:
  AdamConfig cfg_;
  std::vector<Matrix> mW_, vW_;
  std::vector<Vector> mb_, vb_;
  long t_ = 0;
};

}  // namespace agv::learn
