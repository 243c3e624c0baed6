// agv replay: recorded scans of a real sensor (CARMEN logs, LaserScan CSV)
// through the Planner, each with a global path straight ahead along the
// robot's heading, as a vehicle integrator tries a model before it drives.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "agv/planner.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"
#include "files/data_dir.hpp"
#include "logs/scan_log.hpp"
#include "sim/environment.hpp"

namespace agv::cli {
namespace {

struct ReplayArgs {
  std::string scans, model = files::data_path("models/agv_actor.onnx");
  double aisle_width = 2.0;
  std::vector<double> mount;  // X,Y,YAW; default the model's own scanner's
  std::string unseen = "occupied";
  bool json = false;
};

int fail(const Status& s) { return cli::fail("replay", s); }

// The speed the odometry shows between two scans, or `fallback`.
double odometry_speed(const logs::RecordedScan& a, const logs::RecordedScan& b, double fallback) {
  if (!a.odometry || !b.odometry || !(b.stamp > a.stamp)) return fallback;
  const double v = std::hypot(b.odometry->x - a.odometry->x, b.odometry->y - a.odometry->y) / (b.stamp - a.stamp);
  return std::isfinite(v) ? std::clamp(v, 0.0, 2.0) : fallback;
}

// The turn rate between two scans from their odometry [rad/s]; unknown without it.
double odometry_yaw_rate(const logs::RecordedScan& a, const logs::RecordedScan& b) {
  if (!a.odometry || !b.odometry || !(b.stamp > a.stamp)) return kUnknownYawRate;
  const double w = wrap_angle(b.odometry->theta - a.odometry->theta) / (b.stamp - a.stamp);
  return std::isfinite(w) ? w : kUnknownYawRate;
}

int run_replay(const ReplayArgs& a) {
  auto scans = logs::read_scan_log(a.scans);
  if (!scans.ok()) return fail(scans.status());
  auto model = CompiledModel::load_file(a.model);
  if (!model.ok()) return fail(model.status());
  PlannerConfig pc;
  pc.spec = sim::state_spec_for(sim::EnvConfig{});
  const logs::RecordedScan& first = scans->front();
  ScannerInfo scanner;
  scanner.name = "replayed";
  scanner.x = a.mount.empty() ? pc.spec.laser.mount.x : a.mount[0];
  scanner.y = a.mount.empty() ? pc.spec.laser.mount.y : a.mount[1];
  scanner.yaw = a.mount.empty() ? pc.spec.laser.mount_yaw : a.mount[2];
  scanner.angle_min = first.angle_min;
  scanner.angle_increment = first.angle_increment;
  scanner.beams = static_cast<int>(first.ranges.size());
  scanner.range_min = first.range_min;
  scanner.range_max = first.range_max;
  pc.scanners = {scanner};
  pc.unseen = a.unseen == "free" ? UnseenRule::free : UnseenRule::occupied;
  pc.recovery.check_progress = false;  // the logged robot does not drive the planner's commands
  pc.back_up.cold_start = false;        // nor does it move where a back-up would take it: it never has a trail
  auto planner = Planner::create(*model, pc);
  if (!planner.ok()) return fail(planner.error());
  const std::vector<Vec2> line{{-1.0, 0.0}, {50.0, 0.0}};
  auto path = GlobalPath::create(line, a.aisle_width);
  if (!path.ok()) return fail(Status{path.status().code(), "--aisle-width: " + path.status().message()});
  planner->prepare(*path);

  std::map<std::string, int> reasons;
  std::vector<double> micros;
  micros.reserve(scans->size());
  int errors = 0, unsafe = 0;
  const Pose2 pose{0.0, 0.0, 0.0};  // the robot at the path's start, heading along it
  for (std::size_t i = 0; i < scans->size(); ++i) {
    const logs::RecordedScan& s = (*scans)[i];
    const double speed = odometry_speed(i > 0 ? (*scans)[i - 1] : s, s, planner->last_speed());
    const LaserScan msg{s.angle_min, s.angle_increment, s.ranges, {}, s.stamp};
    const auto t0 = std::chrono::steady_clock::now();
    const double yaw_rate = i > 0 ? odometry_yaw_rate((*scans)[i - 1], s) : kUnknownYawRate;
    const Decision d = planner->decide(std::span<const LaserScan>(&msg, 1), pose, *path, speed, -1.0, s.stamp, yaw_rate);
    micros.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    ++reasons[to_string(d.reason)];
    if (!d.status.ok()) ++errors;
    // A moving decision must leave its body's sweep along the arc free for
    // the braking distance, against the real returns (and the virtual walls).
    const bool moving = d.status.ok() && d.speed > 0.0;
    const bool clear = !moving || planner->state_builder().free_lengths_for(d.curvature).collision >= pc.shield.braking_distance(d.speed);
    unsafe += !clear;
    if (a.json) {
      nlohmann::json j{{"i", i}, {"curvature", d.curvature}, {"speed", d.speed}, {"reason", to_string(d.reason)},
                       {"shield", d.shield_intervened}, {"blind_sectors", d.blind_sectors}};
      if (!d.status.ok()) j["error"] = printable(s.line ? a.scans + ":" + std::to_string(s.line) + ": " + d.status.message() : d.status.message());
      if (!clear) j["unsafe"] = true;
      std::cout << j.dump() << "\n";
    }
  }
  std::sort(micros.begin(), micros.end());
  const auto pct = [&](double p) { return micros[static_cast<std::size_t>(p * static_cast<double>(micros.size() - 1))]; };
  nlohmann::json sum{{"scans", scans->size()},
                     {"errors", errors},
                     {"unsafe", unsafe},
                     {"reasons", reasons},
                     {"decide_p50_us", pct(0.5)},
                     {"decide_p99_us", pct(0.99)},
                     {"unseen_sectors", planner->unseen_sectors()}};
  if (a.json) {
    std::cout << nlohmann::json{{"summary", sum}}.dump() << "\n";
  } else {
    std::printf("%s: %zu scans, %d errors, %d unsafe moving decisions; decide p50 %.1f us, p99 %.1f us\n", printable(a.scans).c_str(),
                scans->size(), errors, unsafe, pct(0.5), pct(0.99));
    for (const auto& [r, n] : reasons) std::printf("  %-12s %d\n", r.c_str(), n);
    for (const std::string& u : planner->unseen_sectors())
      std::printf("  unseen by this scanner (read as %s): %s\n", a.unseen.c_str(), u.c_str());
  }
  return errors == 0 && unsafe == 0 ? 0 : 1;
}

}  // namespace

Runner add_replay_command(CLI::App& app) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* sub = app.add_subcommand("replay", "Run recorded laser scans (CARMEN FLASER logs, LaserScan CSV) through the planner");
  sub->add_option("--scans", args->scans, "CARMEN log or CSV (stamp,angle_min,angle_increment,range_min,range_max,ranges...)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--model", args->model, "Actor ONNX file (default: the shipped model)")->check(CLI::ExistingFile);
  sub->add_option("--aisle-width", args->aisle_width, "Width of the virtual aisle around the straight path [m]")->check(CLI::Range(0.5, 50.0));
  sub->add_option("--scan-mount", args->mount, "The scanner's mount X,Y,YAW in the body frame [m, m, rad] (default: the model's own)")
      ->delimiter(',')
      ->expected(3)
      ->check(CLI::Range(-100.0, 100.0));
  sub->add_option("--unseen", args->unseen, "How the model's beams this scanner cannot see are read: occupied (blind) | free")
      ->check(CLI::IsMember({"occupied", "free"}));
  sub->add_flag("--json", args->json, "One JSON line per decision (i, curvature, speed, reason, shield), then {\"summary\": ...}");
  return [args] { return run_replay(*args); };
}

}  // namespace agv::cli
