#include "ros2/ros2_vehicle.hpp"

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "ros2/ros2_topics.hpp"
#include "sim/path_smoother.hpp"
#include "sim/scenario.hpp"

namespace agv::ros2 {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

// The latest of each input, with when it arrived (steady clock).
struct Inputs {
  std::vector<float> ranges;
  double angle_min = 0, angle_increment = 0, range_min = 0, range_max = 0, scan_stamp = -1;
  std::optional<Clock::time_point> scan_at, odom_at;
  Pose2 pose;
  double speed = 0.0, yaw_rate = kUnknownYawRate;
  std::vector<Vec2> plan;
  bool new_plan = false;
};

void take_scans(const dds::Endpoint& e, Inputs& in) {
  dds::take_each<sensor_msgs_msg_dds__LaserScan_>(e.entity, [&](const sensor_msgs_msg_dds__LaserScan_& m) {
    in.ranges.assign(m.ranges._buffer, m.ranges._buffer + m.ranges._length);
    in.angle_min = m.angle_min, in.angle_increment = m.angle_increment, in.range_min = m.range_min, in.range_max = m.range_max;
    in.scan_stamp = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec;
    in.scan_at = Clock::now();
  });
}

void take_odometry(const dds::Endpoint& e, Inputs& in) {
  dds::take_each<nav_msgs_msg_dds__Odometry_>(e.entity, [&](const nav_msgs_msg_dds__Odometry_& m) {
    const auto& p = m.pose.pose;
    if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y)) return;
    in.pose = {p.position.x, p.position.y, yaw_of(p.orientation)};
    in.speed = m.twist.twist.linear.x;
    in.yaw_rate = std::isfinite(m.twist.twist.angular.z) ? m.twist.twist.angular.z : kUnknownYawRate;
    in.odom_at = Clock::now();
  });
}

void take_plan(const dds::Endpoint& e, Inputs& in) {
  dds::take_each<nav_msgs_msg_dds__Path_>(e.entity, [&](const nav_msgs_msg_dds__Path_& m) {
    in.plan.clear();
    for (std::uint32_t i = 0; i < m.poses._length && i < sim::kMaxPathItems; ++i)
      in.plan.push_back({m.poses._buffer[i].pose.position.x, m.poses._buffer[i].pose.position.y});
    in.new_plan = true;
  });
}

// A received plan as the planner's global path: densified every 5 cm and
// smoothed (CHOLMOD), as scenario paths are.
Result<GlobalPath> to_global_path(const std::vector<Vec2>& plan, double aisle_width) {
  const std::vector<sim::PathItem> items(plan.begin(), plan.end());
  AGV_ASSIGN_OR_RETURN(std::vector<Vec2> dense, sim::densify_path(items, 0.05));
  AGV_ASSIGN_OR_RETURN(std::vector<Vec2> smooth, sim::smooth_path(dense));
  return GlobalPath::create(smooth, aisle_width);
}

}  // namespace

Status run_vehicle(std::shared_ptr<const CompiledModel> model, const VehicleConfig& cfg, const PlannerConfig& planner_cfg,
                   const std::function<void(const Command&)>& on_command, const std::function<void(const dds::PolicyEvent&)>& on_event,
                   const std::function<bool()>& stop) {
  AGV_ASSIGN_OR_RETURN(dds::Entity participant, dds::make_participant(static_cast<dds_domainid_t>(cfg.domain)));
  AGV_ASSIGN_OR_RETURN(dds::Endpoint scans, open(participant, &sensor_msgs_msg_dds__LaserScan__desc, cfg.scan_topic, Profile::sensor_data, dds::Role::reader));
  AGV_ASSIGN_OR_RETURN(dds::Endpoint odom, open(participant, &nav_msgs_msg_dds__Odometry__desc, cfg.odom_topic, Profile::default_, dds::Role::reader));
  AGV_ASSIGN_OR_RETURN(dds::Endpoint plan, open(participant, &nav_msgs_msg_dds__Path__desc, cfg.plan_topic, Profile::default_, dds::Role::reader));
  AGV_ASSIGN_OR_RETURN(dds::Endpoint cmd, open(participant, &geometry_msgs_msg_dds__Twist__desc, cfg.cmd_vel_topic, Profile::default_, dds::Role::writer));

  const Clock::time_point start = Clock::now();
  Inputs in;
  std::unique_ptr<dds::HotSwapVehicle> vehicle;  // its planners, from the first scan on
  std::optional<GlobalPath> path;
  auto publish = [&](double linear, double angular, bool stale, std::string reason) {
    const geometry_msgs_msg_dds__Twist_ t{{linear, 0.0, 0.0}, {0.0, 0.0, angular}};
    (void)dds_write(cmd.entity.get(), &t);
    on_command({since(start), linear, angular, stale, std::move(reason)});
  };
  // Inputs are taken every 10 ms, so their arrival times are known to 10 ms
  // and stale input stops the robot at once; commands go out every period.
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg.period));
  const auto poll = std::chrono::milliseconds(10);
  auto next_command = Clock::now() + period;
  bool stopped_stale = false;
  while (since(start) < cfg.seconds && !stop()) {
    std::this_thread::sleep_until(std::min(next_command, Clock::now() + poll));
    take_scans(scans, in);
    take_odometry(odom, in);
    take_plan(plan, in);
    if (!vehicle) {  // the scanner's geometry comes with its first message
      if (!in.scan_at) {
        if (since(start) > cfg.first_scan_wait)
          return {StatusCode::io_error, "no LaserScan on " + dds_topic(cfg.scan_topic) + " within " + std::to_string(cfg.first_scan_wait) + " s"};
        if (Clock::now() >= next_command) next_command += period, publish(0.0, 0.0, true, "no scan yet");
        continue;
      }
      PlannerConfig pc = planner_cfg;
      ScannerInfo s;
      s.name = cfg.scan_topic;
      const std::array<double, 3> mount =
          cfg.scan_mount.value_or(std::array<double, 3>{pc.spec.laser.mount.x, pc.spec.laser.mount.y, pc.spec.laser.mount_yaw});
      s.x = mount[0], s.y = mount[1], s.yaw = mount[2];
      s.angle_min = in.angle_min, s.angle_increment = in.angle_increment, s.beams = static_cast<int>(in.ranges.size());
      s.range_min = in.range_min, s.range_max = in.range_max;
      pc.scanners = {s};
      dds::SubscriberConfig sc;
      sc.domain = static_cast<dds_domainid_t>(cfg.domain);
      sc.vehicle_id = cfg.vehicle_id;
      sc.verifier.trusted.assign(cfg.trusted.begin(), cfg.trusted.end());
      auto v = dds::HotSwapVehicle::start(model, pc, sc, cfg.rollout, on_event);
      if (!v.ok()) return v.status();
      vehicle = std::move(v).value();
    }
    if (in.new_plan) {
      in.new_plan = false;
      auto g = to_global_path(in.plan, cfg.aisle_width);
      if (g.ok()) path.emplace(std::move(g).value());
      else path.reset();  // a plan it cannot follow: stop until a good one comes
    }
    const bool scan_fresh = in.scan_at && std::chrono::duration<double>(Clock::now() - *in.scan_at).count() <= cfg.stale_after;
    const bool odom_fresh = in.odom_at && std::chrono::duration<double>(Clock::now() - *in.odom_at).count() <= cfg.stale_after;
    const bool fresh = scan_fresh && odom_fresh && path;
    const bool now_stale = !fresh && !stopped_stale;  // stop at once, not at the next period
    stopped_stale = !fresh;
    if (!now_stale && Clock::now() < next_command) continue;
    next_command = Clock::now() + period;
    if (!fresh) {
      publish(0.0, 0.0, true, !scan_fresh ? "scan stale" : !odom_fresh ? "odometry stale" : "no usable path");
      continue;
    }
    const LaserScan msg{in.angle_min, in.angle_increment, in.ranges, {}, in.scan_stamp};
    dds::SlotEntry* e = vehicle->slot().acquire();  // one model for the whole decision
    const Decision d = e->planner.decide(std::span<const LaserScan>(&msg, 1), in.pose, *path, in.speed, -1.0, -1.0, in.yaw_rate);
    vehicle->rollout().observe(d, e->planner.last_state(), false);  // a real robot's contacts are its bumper's to report
    publish(d.speed, d.speed * d.curvature, false, d.status.ok() ? to_string(d.reason) : "bad_input: " + d.status.message());
  }
  publish(0.0, 0.0, true, "stopped");
  return Status::Ok();
}

}  // namespace agv::ros2
