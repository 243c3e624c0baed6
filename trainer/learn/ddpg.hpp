#pragma once
// DDPG (the paper's eqs. (5)-(7)) with TD3 as an option, top to bottom.
//
//   acting:  A = mu_theta(S) + N, N zero-mean Gaussian (eq. 5), clipped to [-1, 1]
//   actor:   maximize q = Q_w(S, mu_theta(S))                          (eq. 6)
//   critic:  minimize (Q_w(S, A) - q_target)^2,
//            q_target = R + gamma * Q_w'(S', mu_theta'(S'))            (eq. 7)
//   targets: theta' <- tau theta + (1 - tau) theta', w' likewise
//
// TD3 (Fujimoto et al., 2018): two critics and the minimum of their targets,
// the actor and targets updated every `policy_delay` critic updates, and
// target policy smoothing (clipped Gaussian noise on mu_theta'(S')).
#include "learn/mlp.hpp"
#include "learn/replay_buffer.hpp"

namespace agv::learn {

struct LearnerConfig {
  bool td3 = false;
  std::vector<int> actor_hidden{128, 128};
  std::vector<int> critic_hidden{128, 128};
  float gamma = 0.99f;
  float tau = 0.005f;
  float actor_lr = 3e-4f;
  float critic_lr = 3e-4f;
  int batch_size = 256;
  int policy_delay = 2;            // TD3
  float target_noise = 0.2f;       // TD3 target policy smoothing sigma
  float target_noise_clip = 0.5f;  // TD3
  Products products = Products::fp32;  // of the batched products (mlp.hpp)
};

struct UpdateStats {
  float critic_loss = 0.0f;
  float actor_q = 0.0f;  // mean Q(S, mu(S)) of the last actor update
};

class DdpgLearner {
 public:
  DdpgLearner(int state_size, int action_size, const LearnerConfig& cfg, sim::Rng& init_rng);

  // One update on a batch; `rng` draws TD3's smoothing noise.
  UpdateStats update(const Batch& b, sim::Rng& rng);
  // mu_theta(S) for one state (no noise).
  void act(std::span<const float> state, std::span<float> action) const;

  const Mlp& actor() const { return actor_; }
  long updates() const { return updates_; }
  const LearnerConfig& config() const { return cfg_; }

  // Everything a checkpoint must hold.
  struct State {
    Mlp *actor, *actor_target, *critic1, *critic1_target, *critic2, *critic2_target;
    Adam *actor_opt, *critic1_opt, *critic2_opt;
    long* updates;
  };
  State state();

 private:
  void critic_step(Mlp& critic, Adam& opt, const Matrix& sa, float& loss);

  LearnerConfig cfg_;
  int S_, A_;
  Mlp actor_, actor_target_, critic1_, critic1_target_, critic2_, critic2_target_;
  Adam actor_opt_, critic1_opt_, critic2_opt_;
  long updates_ = 0;
  UpdateStats last_;
  // Scratch reused across updates.
  Matrix sa_, a_next_, sa_next_, q1_next_, q2_next_, dq_, dsa_;
  Eigen::RowVectorXf target_, err_;
  MlpGrad g_;
};

}  // namespace agv::learn
