// agv drive --ros2: the planner as a vehicle node on a ROS 2 system's topics
// (rmw_cyclonedds_cpp on the same domain), without ROS 2 installed.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/arg_checks.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"
#include "cli/policy_events.hpp"
#include "files/data_dir.hpp"
#include "ros2/ros2_vehicle.hpp"
#include "sim/environment.hpp"

namespace agv::cli {
namespace {

struct DriveArgs {
  bool ros2 = false, json = false;
  std::string model = files::data_path("models/agv_actor.onnx");
  std::vector<double> mount;
  std::vector<std::string> trust;
  std::string traffic = "right";
  ros2::VehicleConfig cfg;
};

std::atomic<bool> g_drive_stop{false};
extern "C" void drive_stop(int) { g_drive_stop.store(true); }

int run_drive(DriveArgs a) {
  if (!a.ros2) return fail("drive", "give --ros2: the only transport so far is ROS 2 topics over DDS");
  auto model = CompiledModel::load_file(a.model);
  if (!model.ok()) return fail("drive", model.status());
  auto trusted = dds::load_public_keys(a.trust);
  if (!trusted.ok()) return fail("drive", trusted.status());
  a.cfg.trusted = *trusted;
  if (!a.mount.empty()) a.cfg.scan_mount = std::array<double, 3>{a.mount[0], a.mount[1], a.mount[2]};
  PlannerConfig pc;
  pc.spec = sim::state_spec_for(sim::EnvConfig{});
  pc.give_way.enabled = a.traffic != "none";
  pc.give_way.keep_left = a.traffic == "left";
  std::signal(SIGINT, drive_stop);
  std::signal(SIGTERM, drive_stop);
  std::string last_reason;
  long commands = 0, stale = 0;
  const Status s = ros2::run_vehicle(
      *model, a.cfg, pc,
      [&](const ros2::Command& c) {
        ++commands;
        stale += c.stale;
        if (a.json) {
          std::cout << nlohmann::json{{"t", c.t}, {"linear_x", c.linear}, {"angular_z", c.angular}, {"stale", c.stale}, {"reason", c.reason}}.dump()
                    << std::endl;
        } else if (c.reason != last_reason) {
          std::printf("%7.2f s  %s  (linear.x %.2f, angular.z %.2f)\n", c.t, c.reason.c_str(), c.linear, c.angular);
          std::fflush(stdout);
        }
        last_reason = c.reason;
      },
      [&](const dds::PolicyEvent& e) {
        std::cout << policy_event_json(e).dump() << std::endl;
      },
      [] { return g_drive_stop.load(); });
  if (!s.ok()) return fail("drive", s);
  if (!a.json) std::printf("published %ld commands on %s, %ld of them zero for stale or missing input\n", commands,
                           a.cfg.cmd_vel_topic.c_str(), stale);
  return 0;
}

}  // namespace

Runner add_drive_command(CLI::App& app) {
  auto a = std::make_shared<DriveArgs>();
  CLI::App* sub = app.add_subcommand("drive", "Drive a robot through its ROS 2 topics over DDS (no ROS 2 needed): scan, odom, plan in; cmd_vel out");
  sub->add_flag("--ros2", a->ros2, "Speak ROS 2 (rmw_cyclonedds_cpp's wire format, topics rt/<name>)")->required();
  sub->add_option("--domain", a->cfg.domain, "DDS domain id = ROS_DOMAIN_ID (CYCLONEDDS_URI is honoured)")->check(CLI::Range(0, 230));
  sub->add_option("--model", a->model, "Actor ONNX file (default: the shipped model)")->check(CLI::ExistingFile);
  sub->add_option("--scan-topic", a->cfg.scan_topic, "sensor_msgs/LaserScan in (sensor-data QoS)");
  sub->add_option("--odom-topic", a->cfg.odom_topic, "nav_msgs/Odometry in: pose and measured speed");
  sub->add_option("--plan-topic", a->cfg.plan_topic, "nav_msgs/Path in: the global path, same frame as the odometry");
  sub->add_option("--cmd-vel-topic", a->cfg.cmd_vel_topic, "geometry_msgs/Twist out, every 0.1 s");
  sub->add_option("--scan-mount", a->mount, "The scanner's mount X,Y,YAW in the body frame (default: the model's own)")
      ->delimiter(',')
      ->expected(3)
      ->check(CLI::Range(-100.0, 100.0));
  sub->add_option("--aisle-width", a->cfg.aisle_width, "Aisle width around the received path [m]")->check(CLI::Range(0.5, 50.0));
  sub->add_option("--seconds", a->cfg.seconds, "Run this long")->check(finite_positive());
  sub->add_option("--traffic", a->traffic, "The side the site's AGVs keep to: right (default), left, or none (no giving way in its own half)")
      ->check(CLI::IsMember({"right", "left", "none"}));
  sub->add_option("--trust", a->trust, "Public key(s) whose signed models it takes over agv/policy (agv keygen); none: it keeps its model")
      ->check(CLI::ExistingFile);
  sub->add_option("--vehicle-id", a->cfg.vehicle_id, "Its name in agv fleet and in model events");
  sub->add_flag("--json", a->json, "One JSON line per published command (t, linear_x, angular_z, stale, reason)");
  return [a] { return run_drive(*a); };
}

}  // namespace agv::cli
