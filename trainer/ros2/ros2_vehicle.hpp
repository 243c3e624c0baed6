#pragma once
// A vehicle node on a ROS 2 system's topics, without ROS 2 installed: it
// takes sensor_msgs/LaserScan, nav_msgs/Odometry (pose and measured speed)
// and nav_msgs/Path (densified and smoothed as scenario paths are), and
// publishes geometry_msgs/Twist at 10 Hz: linear.x = speed, angular.z =
// speed x curvature. When scans or odometry go stale (no message for
// `stale_after`) or there is no path yet, it publishes a zero Twist. It takes
// signed hot-pushed models as `agv vehicle` does (dds/hot_swap_vehicle.hpp).
//
// Frames: the path and the odometry pose in one fixed frame (odom or map,
// whatever the robot publishes both in); the scanner's mount in the body
// frame (REP 103).
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "agv/dds/hot_swap_vehicle.hpp"
#include "agv/onnx_model.hpp"
#include "agv/planner.hpp"

namespace agv::ros2 {

struct VehicleConfig {
  int domain = 0;
  std::string scan_topic = "/scan", odom_topic = "/odom", plan_topic = "/plan", cmd_vel_topic = "/cmd_vel";
  std::optional<std::array<double, 3>> scan_mount;  // x, y, yaw; default the model's own scanner's
  double aisle_width = 2.0;   // [m] around the received path
  double period = 0.1;        // [s] between commands
  double stale_after = 0.2;   // [s] without a scan or odometry: a zero Twist at once (inputs are polled every 10 ms)
  double seconds = 60.0;      // run this long
  double first_scan_wait = 10.0;  // [s]: the scanner's geometry comes from its first message
  // Signed hot-pushed models on agv/policy (same domain), as `agv vehicle`
  // takes them: verified against these keys, tried in shadow, on probation.
  std::vector<std::shared_ptr<dds::Ed25519Key>> trusted;
  std::string vehicle_id = "ros2-vehicle";
  dds::RolloutConfig rollout;
};

// What each period published, and why.
struct Command {
  double t = 0.0;          // [s] since start
  double linear = 0.0, angular = 0.0;
  bool stale = false;      // no fresh scan, odometry or path: zero
  std::string reason;      // the decision's reason, or what is missing
};

// Runs the node until `cfg.seconds` pass or `stop()` returns true.
// `on_command` sees every published command, `on_event` every model event.
// Errors: the model or the participant could not be set up, or no scan came
// within first_scan_wait.
Status run_vehicle(std::shared_ptr<const CompiledModel> model, const VehicleConfig& cfg, const PlannerConfig& planner,
                   const std::function<void(const Command&)>& on_command, const std::function<void(const dds::PolicyEvent&)>& on_event,
                   const std::function<bool()>& stop);

}  // namespace agv::ros2
