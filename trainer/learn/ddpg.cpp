#include "learn/ddpg.hpp"

#include <algorithm>

namespace agv::learn {
namespace {

std::vector<int> sizes(int in, const std::vector<int>& hidden, int out) {
  std::vector<int> s{in};
  s.insert(s.end(), hidden.begin(), hidden.end());
  s.push_back(out);
  return s;
}

// [S; A] stacked as critic input.
void stack(const Matrix& s, const Matrix& a, Matrix& out) {
  out.resize(s.rows() + a.rows(), s.cols());
  out.topRows(s.rows()) = s;
  out.bottomRows(a.rows()) = a;
}

}  // namespace

DdpgLearner::DdpgLearner(int state_size, int action_size, const LearnerConfig& cfg, sim::Rng& rng)
    : cfg_(cfg), S_(state_size), A_(action_size) {
  actor_ = Mlp(sizes(S_, cfg.actor_hidden, A_), Activation::relu, Activation::tanh, rng);
  critic1_ = Mlp(sizes(S_ + A_, cfg.critic_hidden, 1), Activation::relu, Activation::none, rng);
  critic2_ = Mlp(sizes(S_ + A_, cfg.critic_hidden, 1), Activation::relu, Activation::none, rng);
  for (Mlp* net : {&actor_, &critic1_, &critic2_}) net->set_products(cfg.products);
  actor_target_ = actor_;
  critic1_target_ = critic1_;
  critic2_target_ = critic2_;
  actor_opt_ = Adam(actor_, {cfg.actor_lr});
  critic1_opt_ = Adam(critic1_, {cfg.critic_lr});
  critic2_opt_ = Adam(critic2_, {cfg.critic_lr});
}

// Against target_ (eq. 7), set by update().
void DdpgLearner::critic_step(Mlp& critic, Adam& opt, const Matrix& sa, float& loss) {
  const Matrix& q = critic.forward(sa);
  err_ = q.row(0) - target_;
  loss = err_.squaredNorm() / static_cast<float>(err_.size());
  dq_ = (2.0f / static_cast<float>(err_.size())) * err_;
  critic.backward(dq_, &g_, nullptr);
  opt.step(critic, g_);
}

UpdateStats DdpgLearner::update(const Batch& b, sim::Rng& rng) {
  const int B = static_cast<int>(b.s.cols());
  // q_target = R + gamma * Q'(S', mu'(S')), eq. (7).
  actor_target_.predict(b.s_next, a_next_);
  if (cfg_.td3) {
    for (int j = 0; j < B; ++j)
      for (int i = 0; i < A_; ++i) {
        const float eps = std::clamp(static_cast<float>(rng.normal()) * cfg_.target_noise, -cfg_.target_noise_clip,
                                     cfg_.target_noise_clip);
        a_next_(i, j) = std::clamp(a_next_(i, j) + eps, -1.0f, 1.0f);
      }
  }
  stack(b.s_next, a_next_, sa_next_);
  critic1_target_.predict(sa_next_, q1_next_);
  if (cfg_.td3) {
    critic2_target_.predict(sa_next_, q2_next_);
    q1_next_ = q1_next_.cwiseMin(q2_next_);
  }
  target_ = b.r + cfg_.gamma * b.not_terminal.cwiseProduct(q1_next_.row(0));

  stack(b.s, b.a, sa_);
  critic_step(critic1_, critic1_opt_, sa_, last_.critic_loss);
  if (cfg_.td3) {
    float loss2 = 0.0f;
    critic_step(critic2_, critic2_opt_, sa_, loss2);
    last_.critic_loss = 0.5f * (last_.critic_loss + loss2);
  }
  ++updates_;

  if (!cfg_.td3 || updates_ % cfg_.policy_delay == 0) {
    // Actor: ascend Q(S, mu(S)), eq. (6): dL/dA through the critic, then the actor.
    const Matrix& a = actor_.forward(b.s);
    stack(b.s, a, sa_);
    const Matrix& q = critic1_.forward(sa_);
    last_.actor_q = q.mean();
    dq_.setConstant(1, B, -1.0f / static_cast<float>(B));
    critic1_.backward(dq_, nullptr, &dsa_, S_);  // dL/dA only: the critic is not stepped here
    actor_.backward(dsa_, &g_, nullptr);
    actor_opt_.step(actor_, g_);
    actor_target_.soft_update(actor_, cfg_.tau);
    critic1_target_.soft_update(critic1_, cfg_.tau);
    if (cfg_.td3) critic2_target_.soft_update(critic2_, cfg_.tau);
  }
  return last_;
}

void DdpgLearner::act(std::span<const float> state, std::span<float> action) const {
  Matrix x = Eigen::Map<const Matrix>(state.data(), S_, 1), y;
  actor_.predict(x, y);
  std::copy(y.data(), y.data() + A_, action.begin());
}

DdpgLearner::State DdpgLearner::state() {
  return {&actor_, &actor_target_, &critic1_, &critic1_target_, &critic2_, &critic2_target_,
          &actor_opt_, &critic1_opt_, &critic2_opt_, &updates_};
}

}  // namespace agv::learn
