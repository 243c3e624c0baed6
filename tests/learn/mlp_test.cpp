#include "learn/mlp.hpp"

#include <gtest/gtest.h>

#include "learn/ddpg.hpp"
#include "learn/gemm_avx512.hpp"

namespace agv::learn {
namespace {

// L = sum(C .* f(X)) in double, for central differences.
template <typename F>
double loss_of(F&& f, const Matrix& c) {
  const Matrix y = f();
  return (y.cast<double>().array() * c.cast<double>().array()).sum();
}

// Checks every parameter's analytic gradient against central differences.
void check_gradients(Mlp& net, const MlpGrad& g, const std::function<double()>& loss) {
  const float eps = 1e-3f;
  int checked = 0;
  for (std::size_t l = 0; l < net.layers().size(); ++l) {
    for (int pass = 0; pass < 2; ++pass) {
      float* p = pass == 0 ? net.layers()[l].W.data() : net.layers()[l].b.data();
      const float* analytic = pass == 0 ? g.dW[l].data() : g.db[l].data();
      const Eigen::Index n = pass == 0 ? net.layers()[l].W.size() : net.layers()[l].b.size();
      for (Eigen::Index i = 0; i < n; ++i) {
        const float saved = p[i];
        p[i] = saved + eps;
        const double up = loss();
        p[i] = saved - eps;
        const double down = loss();
        p[i] = saved;
        const double numeric = (up - down) / (2.0 * eps);
        EXPECT_NEAR(analytic[i], numeric, 2e-3 + 2e-2 * std::abs(numeric)) << "layer " << l << (pass ? " b" : " W") << "[" << i << "]";
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40);
}

TEST(MlpGradients, ActorMatchesFiniteDifferences) {
  sim::Rng rng(1);
  Mlp net({5, 8, 7, 3}, Activation::relu, Activation::tanh, rng);
  net.layers().back().W *= 100.0f;  // the output init (+-3e-3) would hide every other term
  const Matrix x = Matrix::Random(5, 4), c = Matrix::Random(3, 4);
  net.forward(x);
  MlpGrad g;
  Matrix dx;
  net.backward(c, &g, &dx);
  check_gradients(net, g, [&] { return loss_of([&] { Matrix y; net.predict(x, y); return y; }, c); });
  // dL/dX too.
  Matrix xp = x;
  const float eps = 1e-3f;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    xp.data()[i] = x.data()[i] + eps;
    Matrix y1;
    net.predict(xp, y1);
    xp.data()[i] = x.data()[i] - eps;
    Matrix y2;
    net.predict(xp, y2);
    xp.data()[i] = x.data()[i];
    const double numeric = ((y1 - y2).cast<double>().array() * c.cast<double>().array()).sum() / (2 * eps);
    EXPECT_NEAR(dx.data()[i], numeric, 2e-3 + 2e-2 * std::abs(numeric));
  }
}

TEST(MlpGradients, CriticMatchesFiniteDifferences) {
  sim::Rng rng(2);
  Mlp critic({6, 9, 9, 1}, Activation::relu, Activation::none, rng);
  critic.layers().back().W *= 100.0f;
  const Matrix x = Matrix::Random(6, 5), c = Matrix::Random(1, 5);
  critic.forward(x);
  MlpGrad g;
  critic.backward(c, &g, nullptr);
  check_gradients(critic, g, [&] { return loss_of([&] { Matrix y; critic.predict(x, y); return y; }, c); });
}

TEST(MlpGradients, ActorThroughCriticMatchesFiniteDifferences) {
  // L = -mean_j Q([s_j; mu(s_j)]): the DDPG actor loss of eq. (6).
  sim::Rng rng(3);
  Mlp actor({4, 6, 2}, Activation::relu, Activation::tanh, rng);
  Mlp critic({6, 7, 1}, Activation::relu, Activation::none, rng);
  actor.layers().back().W *= 100.0f;
  critic.layers().back().W *= 100.0f;
  const Matrix s = Matrix::Random(4, 3);
  auto loss = [&] {
    Matrix a, q;
    actor.predict(s, a);
    Matrix sa(6, 3);
    sa << s, a;
    critic.predict(sa, q);
    return -q.cast<double>().mean();
  };
  const Matrix& a = actor.forward(s);
  Matrix sa(6, 3);
  sa << s, a;
  critic.forward(sa);
  MlpGrad ga;
  Matrix da;
  critic.backward(Matrix::Constant(1, 3, -1.0f / 3.0f), nullptr, &da, 4);  // the action rows only
  ASSERT_EQ(da.rows(), 2);
  actor.backward(da, &ga, nullptr);
  check_gradients(actor, ga, loss);
}

TEST(Adam, FirstStepMovesByTheLearningRateAndDescends) {
  sim::Rng rng(4);
  Mlp net({2, 1}, Activation::none, Activation::none, rng);
  Adam opt(net, {0.1f});
  MlpGrad g{{Matrix::Constant(1, 2, 3.0f)}, {Vector::Constant(1, -5.0f)}};
  const Matrix w0 = net.layers()[0].W;
  const Vector b0 = net.layers()[0].b;
  opt.step(net, g);
  // Bias-corrected: the first step is lr * sign(g) whatever the magnitude.
  EXPECT_NEAR(net.layers()[0].W(0, 0), w0(0, 0) - 0.1f, 1e-5);
  EXPECT_NEAR(net.layers()[0].b(0), b0(0) + 0.1f, 1e-5);
  EXPECT_EQ(opt.steps(), 1);
}

TEST(Mlp, SoftUpdateInterpolates) {
  sim::Rng rng(5);
  Mlp a({3, 4, 2}, Activation::relu, Activation::tanh, rng), b({3, 4, 2}, Activation::relu, Activation::tanh, rng);
  Mlp c = a;
  c.soft_update(b, 0.25f);
  EXPECT_TRUE(c.layers()[0].W.isApprox(0.25f * b.layers()[0].W + 0.75f * a.layers()[0].W));
  c.soft_update(b, 1.0f);
  EXPECT_TRUE(c.layers()[1].b.isApprox(b.layers()[1].b));
}

// With gamma = 0 the critic must converge to the reward itself: the critic
// loss of the first and the last of 400 updates.
std::pair<float, float> critic_loss_learning_a_constant(Products products) {
  LearnerConfig cfg;
  cfg.gamma = 0.0f;
  cfg.critic_lr = 1e-3f;
  cfg.actor_hidden = {16};
  cfg.critic_hidden = {16};
  cfg.batch_size = 32;
  cfg.products = products;
  sim::Rng rng(6);
  DdpgLearner learner(3, 2, cfg, rng);
  Batch b;
  b.s = Matrix::Random(3, 32);
  b.a = Matrix::Random(2, 32);
  b.s_next = Matrix::Random(3, 32);
  b.r = Eigen::RowVectorXf::Constant(32, 2.0f);
  b.not_terminal = Eigen::RowVectorXf::Ones(32);
  float first = 0, last = 0;
  for (int i = 0; i < 400; ++i) {
    const UpdateStats s = learner.update(b, rng);
    if (i == 0) first = s.critic_loss;
    last = s.critic_loss;
  }
  return {first, last};
}

TEST(Ddpg, CriticLearnsAConstantReward) {
  const auto [first, last] = critic_loss_learning_a_constant(Products::fp32);
  EXPECT_GT(first, 1.0f);
  EXPECT_LT(last, 0.05f * first);
}

TEST(Ddpg, CriticLearnsAConstantRewardWithBf16Products) {
  if (!gemm_avx512_bf16_available()) GTEST_SKIP() << "this CPU has no AVX512_BF16: products: bf16 runs in fp32 here";
  const auto [first, last] = critic_loss_learning_a_constant(Products::bf16);
  EXPECT_GT(first, 1.0f);
  EXPECT_LT(last, 0.05f * first);
}

// The same weights give nearly the same outputs with bf16 products, but not
// the same: the setting reaches the products (operands of 8-bit mantissa).
TEST(Mlp, Bf16ProductsStayNearTheFp32Pass) {
  if (!gemm_avx512_bf16_available()) GTEST_SKIP() << "this CPU has no AVX512_BF16: products: bf16 runs in fp32 here";
  sim::Rng rng(2);
  Mlp fp32({52, 128, 128, 4}, Activation::relu, Activation::none, rng);
  Mlp bf16 = fp32;
  bf16.set_products(Products::bf16);
  const Matrix x = Matrix::Random(52, 64);
  const Matrix y32 = fp32.forward(x), y16 = bf16.forward(x);
  const float scale = y32.cwiseAbs().maxCoeff(), off = (y16 - y32).cwiseAbs().maxCoeff();
  EXPECT_GT(off, 0.0f);
  EXPECT_LT(off, 0.02f * scale);
}

}  // namespace
}  // namespace agv::learn
