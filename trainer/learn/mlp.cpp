#include "learn/mlp.hpp"

#include <cblas.h>
#include <malloc.h>

#include <cmath>

#include "learn/gemm_avx512.hpp"

namespace agv::learn {
namespace {

// C = op(A) op(B), resizing C, or C += op(A) op(B) with `accumulate`, with
// OpenBLAS's single-precision GEMM (column-major, one thread: the learner owns
// one core). The batched products of the learner are its hot path; OpenBLAS's
// kernels beat Eigen's here. C is zeroed here and the product always
// accumulates (beta = 1): OpenBLAS's own beta = 0 pass measured slower than a
// memset. A product with one row or an inner size of 1 (the critic's output
// layer) goes to Eigen: it is a GEMV or an outer product, and OpenBLAS's
// packing costs more than it saves there. Measured on the learner bench
// (DDPG, 2x128, batch 256, one core, an AVX2 Zen 3): 555 -> 640 updates/s.
//
// On a CPU with AVX-512 the products go to gemm_avx512 instead (whatever
// kernels OpenBLAS chose for the process), or with Products::bf16 to
// gemm_avx512_bf16 where the CPU has AVX512_BF16: measured in the README's
// "Measured figures".
//
// Set up once: one thread, and freed memory kept in the process. A batch's
// matrices (hundreds of KB each) are freed and allocated again every update;
// glibc would return such memory to the kernel on each free and fault it in
// again, zeroed, on the next use: measured, over 40 % of an update's time
// went to page faults, trimming and zeroing.
template <typename MA, typename MB>
void gemm(bool bf16, const MA& a, bool ta, const MB& b, bool tb, Matrix& c, bool accumulate = false) {
  static const bool set_up = [] {
    openblas_set_num_threads(1);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest: 32 MiB
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    return true;
  }();
  (void)set_up;
  const int m = static_cast<int>(ta ? a.cols() : a.rows());
  const int k = static_cast<int>(ta ? a.rows() : a.cols());
  const int n = static_cast<int>(tb ? b.rows() : b.cols());
  if (m == 1 || k == 1) {  // a row vector or an outer product: Eigen's own kernels, no packing
    if (!accumulate) c.setZero(m, n);
    if (ta && tb) c.noalias() += a.transpose() * b.transpose();
    else if (ta) c.noalias() += a.transpose() * b;
    else if (tb) c.noalias() += a * b.transpose();
    else c.noalias() += a * b;
    return;
  }
  if (!accumulate) {
    c.resize(m, n);
    c.setZero();
  }
  if (gemm_avx512_available()) {
    const auto product = bf16 && gemm_avx512_bf16_available() ? gemm_avx512_bf16 : gemm_avx512;
    product(ta, tb, m, n, k, a.data(), static_cast<int>(a.outerStride()), b.data(), static_cast<int>(b.outerStride()), c.data(), m);
    return;
  }
  cblas_sgemm(CblasColMajor, ta ? CblasTrans : CblasNoTrans, tb ? CblasTrans : CblasNoTrans, m, n, k, 1.0f, a.data(),
              static_cast<int>(a.outerStride()), b.data(), static_cast<int>(b.outerStride()), 1.0f, c.data(), m);
}

// dL/dZ from dL/dY and the activated output Y (all four derivatives can be
// written in terms of Y).
void activation_grad(Activation a, const Matrix& y, Matrix& d) {
  switch (a) {
    case Activation::relu: d = (y.array() > 0.0f).select(d.array(), 0.0f).matrix(); break;
    case Activation::tanh: d = (d.array() * (1.0f - y.array().square())).matrix(); break;
    case Activation::sigmoid: d = (d.array() * y.array() * (1.0f - y.array())).matrix(); break;
    case Activation::leaky_relu: d = (y.array() >= 0.0f).select(d.array(), 0.01f * d.array()).matrix(); break;
    case Activation::none: break;
  }
}

// Z = act(b 1^T + W X): the product accumulates onto the bias.
void dense_forward(bool bf16, const Layer& L, const Matrix& x, Matrix& z) {
  z.resize(L.W.rows(), x.cols());
  z.colwise() = L.b;
  gemm(bf16, L.W, false, x, false, z, true);
  nn::activate(L.act, z);
}

}  // namespace

Mlp::Mlp(const std::vector<int>& sizes, Activation hidden, Activation output, sim::Rng& rng) {
  for (std::size_t i = 0; i + 1 < sizes.size(); ++i) {
    const bool last = i + 2 == sizes.size();
    const float bound = last ? 3e-3f : 1.0f / std::sqrt(static_cast<float>(sizes[i]));
    Layer L;
    L.W = Matrix::NullaryExpr(sizes[i + 1], sizes[i], [&] { return static_cast<float>(rng.uniform(-bound, bound)); });
    L.b = Vector::NullaryExpr(sizes[i + 1], [&] { return static_cast<float>(rng.uniform(-bound, bound)); });
    L.act = last ? output : hidden;
    layers_.push_back(std::move(L));
  }
  outputs_.resize(layers_.size());
  scratch_.resize(layers_.size());
}

const Matrix& Mlp::forward(const Matrix& x) {
  input_ = &x;
  const Matrix* in = &x;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    dense_forward(products_ == Products::bf16, layers_[i], *in, outputs_[i]);
    in = &outputs_[i];
  }
  return outputs_.back();
}

void Mlp::predict(const Matrix& x, Matrix& y) const {
  Matrix h = x, z;
  for (const Layer& L : layers_) {
    dense_forward(products_ == Products::bf16, L, h, z);
    std::swap(h, z);
  }
  y = std::move(h);
}

void Mlp::backward(const Matrix& dy, MlpGrad* grad, Matrix* dx, int dx_from) {
  if (grad) {
    grad->dW.resize(layers_.size());
    grad->db.resize(layers_.size());
  }
  Matrix d = dy;
  const bool bf16 = products_ != Products::fp32;
  for (std::size_t i = layers_.size(); i-- > 0;) {
    activation_grad(layers_[i].act, outputs_[i], d);
    const Matrix& input = i == 0 ? *input_ : outputs_[i - 1];
    if (grad) {
      gemm(bf16, d, false, input, true, grad->dW[i]);
      grad->db[i] = d.rowwise().sum();
    }
    if (i > 0) {
      gemm(bf16, layers_[i].W, true, d, false, scratch_[i]);
      std::swap(d, scratch_[i]);
    } else if (dx) {
      const auto cols = layers_[0].W.cols() - dx_from;
      gemm(bf16, layers_[0].W.rightCols(cols), true, d, false, *dx);
    }
  }
}

void Mlp::soft_update(const Mlp& other, float tau) {
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    layers_[i].W = tau * other.layers_[i].W + (1.0f - tau) * layers_[i].W;
    layers_[i].b = tau * other.layers_[i].b + (1.0f - tau) * layers_[i].b;
  }
}

std::vector<nn::DenseLayer> Mlp::to_dense() const {
  std::vector<nn::DenseLayer> out;
  for (const Layer& L : layers_) out.push_back({L.W, L.b, L.act});
  return out;
}

bool Mlp::finite() const {
  for (const Layer& L : layers_)
    if (!L.W.allFinite() || !L.b.allFinite()) return false;
  return true;
}

std::size_t Mlp::parameter_count() const {
  std::size_t n = 0;
  for (const Layer& L : layers_) n += static_cast<std::size_t>(L.W.size() + L.b.size());
  return n;
}

Adam::Adam(const Mlp& net, const AdamConfig& cfg) : cfg_(cfg) {
  for (const Layer& L : net.layers()) {
    mW_.push_back(Matrix::Zero(L.W.rows(), L.W.cols()));
    vW_.push_back(Matrix::Zero(L.W.rows(), L.W.cols()));
    mb_.push_back(Vector::Zero(L.b.size()));
    vb_.push_back(Vector::Zero(L.b.size()));
  }
}

void Adam::step(Mlp& net, const MlpGrad& g) {
  ++t_;
  const float c1 = 1.0f - std::pow(cfg_.beta1, static_cast<float>(t_));
  const float c2 = 1.0f - std::pow(cfg_.beta2, static_cast<float>(t_));
  const float step = cfg_.lr * std::sqrt(c2) / c1;  // bias correction folded into the step
  const float eps = cfg_.eps * std::sqrt(c2);
  auto update = [&](auto& param, const auto& grad, auto& m, auto& v) {
    m = cfg_.beta1 * m + (1.0f - cfg_.beta1) * grad;
    v = cfg_.beta2 * v + (1.0f - cfg_.beta2) * grad.cwiseProduct(grad);
    param.array() -= step * m.array() / (v.array().sqrt() + eps);
  };
  for (std::size_t i = 0; i < net.layers().size(); ++i) {
    update(net.layers()[i].W, g.dW[i], mW_[i], vW_[i]);
    update(net.layers()[i].b, g.db[i], mb_[i], vb_[i]);
  }
}

}  // namespace agv::learn
