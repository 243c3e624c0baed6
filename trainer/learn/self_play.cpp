#include "learn/self_play.hpp"

#include "policies/policy_driver.hpp"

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
  const int state_size = sim::state_spec_for(env.config()).size();
  const auto make = [&](std::size_t i, const sim::AgvSpec& a) -> Result<std::unique_ptr<policies::Policy>> {
    if (a.planner != "self")
      return Status{StatusCode::invalid_argument, "agvs[" + std::to_string(i) + "]: planner '" + a.planner + "' is not blind | tentacle-rule | self in training"};
    return std::unique_ptr<policies::Policy>(std::make_unique<ActorPolicy>(current, action, state_size));
  };
  return policies::attach_agent_policies(env, scenario, make);
}

}  // namespace agv::learn
