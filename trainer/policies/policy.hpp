#pragma once
// What a driving policy sees and returns in the simulator. Scripted baselines
// and (later) the learned actor implement the same interface.
#include <memory>
#include <span>
#include <string>

#include "agv/global_path.hpp"
#include "agv/state_builder.hpp"

namespace agv::policies {

struct PolicyInput {
  std::span<const float> scan;    // the raw ranges
  const StateBuilder& state;      // holds the last scan's points and projection
  std::span<const float> s;       // the state vector it built
  const GlobalPath& path;
  Pose2 pose;
  double speed = 0.0;             // [m/s] what the AGV drove in the last step (its odometry), not what was commanded
  double goal_s = 0.0;
  double stamp = -1.0;            // when the scan was taken [s] (simulated time)
};

struct Command {
  double curvature = 0.0;  // [1/m]
  double speed = 0.0;      // [m/s]; 0 = stop
  int tentacle = -1;       // index in the reference family, when the policy picks one
  const char* reason = "";  // why, where the policy says (agv::Planner: its DecisionReason)
  bool shield_intervened = false;
};

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  virtual Command act(const PolicyInput& in) = 0;
};

}  // namespace agv::policies
