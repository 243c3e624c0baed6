#pragma once
// Other AGVs as agents: each has its own body, global path and laser, a
// planner handed in from above (eval/agent_drivers: the tentacle rule, or a
// drl model through agv::Planner) and, under it, the safety stop that real
// AGVs' safety laser scanners give them. An AGV without a driver is "blind":
// it follows its path by pure pursuit, as scenario files always meant.
#include <span>

#include "agv/global_path.hpp"
#include "agv/geometry.hpp"
#include "agv/laser_scan.hpp"
#include "sim/footprint.hpp"

namespace agv::sim {

struct AgentView {
  Pose2 pose;
  double speed = 0.0;              // its speed in the last step
  const GlobalPath& path;          // its own global path
  std::span<const float> scan;     // its own laser, this step
  double goal_s = 0.0;             // it drives to its path's end
  double stamp = 0.0;              // simulated time of the scan [s]
};

struct DriveCommand {
  double curvature = 0.0;  // [1/m]
  double speed = 0.0;      // [m/s]; 0 = stop
};

class AgentDriver {
 public:
  virtual ~AgentDriver() = default;
  virtual DriveCommand drive(const AgentView& view) = 0;
};

// The protective field of a safety laser scanner: a box ahead of the body,
// as wide as the body plus `margin` on each side and as long as the braking
// distance at `speed` (v dt + v^2 / (2 decel) + margin). True when any
// return of `scan` lies inside it: the AGV must stop.
struct ProtectiveField {
  double decel = 0.5;   // [m/s^2]
  double margin = 0.1;  // [m]
  double dt = 0.1;      // [s]
};
bool protective_field_blocked(const ProtectiveField& field, const Footprint& body, const LaserConfig& laser,
                              std::span<const float> scan, double speed);

}  // namespace agv::sim
