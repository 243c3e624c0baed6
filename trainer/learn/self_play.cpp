#include "learn/self_play.hpp"

#include "policies/policy_driver.hpp"
#include "policies/scripted_policies.hpp"

namespace agv::learn {
namespace {

// The trained actor without exploration noise: the other AGVs are the scene,
// the ego is the one that explores.
class ActorPolicy : public policies::Policy {
 public:
  ActorPolicy(std::shared_ptr<const CurrentActor> current, const ActionDecodeConfig& action, int state_size)
      : current_(std::move(current)), action_(action), s_(state_size, 1), a_(action.size(), 1) {}

  std::string name() const override { return "self"; }

  policies::Command act(const policies::PolicyInput& in) override {
    std::copy(in.s.begin(), in.s.end(), s_.data());
    if (current_->actor) {
      (*current_->actor)(s_, a_);
    } else {
      for (Eigen::Index k = 0; k < a_.size(); ++k) a_.data()[k] = static_cast<float>(current_->rng->uniform(-1.0, 1.0));
    }
    const Action act = decode_action({a_.data(), static_cast<std::size_t>(a_.size())}, action_);
    return {act.curvature, act.speed, act.k};
  }

 private:
  std::shared_ptr<const CurrentActor> current_;
  ActionDecodeConfig action_;
  Matrix s_, a_;
};

}  // namespace

Status attach_training_drivers(sim::Environment& env, const sim::Scenario& scenario, const std::shared_ptr<const CurrentActor>& current,
                               const ActionDecodeConfig& action) {
  const StateSpec spec = sim::state_spec_for(env.config());
  for (std::size_t i = 0; i < scenario.agvs.size(); ++i) {
    const sim::AgvSpec& a = scenario.agvs[i];
    std::unique_ptr<policies::Policy> policy;
    if (a.planner == "tentacle-rule") {
      policy = policies::make_tentacle_rule_policy(spec, {.speed = a.speed});
    } else if (a.planner == "self") {
      policy = std::make_unique<ActorPolicy>(current, action, spec.size());
    } else if (a.planner != "blind") {
      return {StatusCode::invalid_argument, "agvs[" + std::to_string(i) + "]: planner '" + a.planner + "' is not blind | tentacle-rule | self in training"};
    } else {
      continue;
    }
    env.set_driver(i, std::make_shared<policies::PolicyDriver>(std::move(policy), spec));
  }
  return Status::Ok();
}

}  // namespace agv::learn
