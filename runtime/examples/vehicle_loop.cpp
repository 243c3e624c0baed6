// A minimal vehicle loop that links only agv_runtime: load the actor, give the
// planner a path, and at 10 Hz turn (scan, pose) into a command.
//
//   vehicle_loop MODEL.onnx
//
// The scan here is drawn from one round obstacle so that the example runs on
// its own; a vehicle passes its laser driver's ranges instead.
#include <agv/kinematics.hpp>
#include <agv/planner.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vehicle_loop MODEL.onnx\n");
    return 2;
  }
  auto model = agv::CompiledModel::load_file(argv[1]);
  if (!model.ok()) {
    std::fprintf(stderr, "vehicle_loop: %s\n", model.status().to_string().c_str());
    return 2;
  }
  const agv::PlannerConfig cfg;  // must match the model's contract
  auto planner = agv::Planner::create(*model, cfg);
  if (!planner.ok()) {
    std::fprintf(stderr, "vehicle_loop: %s\n", planner.status().to_string().c_str());
    return 2;
  }
  const std::vector<agv::Vec2> centreline{{0, 0}, {10, 0}};
  auto path = agv::GlobalPath::create(centreline, 2.0);
  planner->prepare(*path);

  const agv::Circle obstacle{{3.0, -0.4}, 0.3};
  agv::Pose2 pose{0, 0, 0};
  std::vector<float> scan(cfg.spec.laser.beams);
  for (int tick = 0; tick < 60; ++tick) {
    // The laser driver's job: ranges at the configured beam angles.
    const agv::Vec2 origin = agv::to_world(pose, cfg.spec.laser.mount);
    for (int i = 0; i < cfg.spec.laser.beams; ++i) {
      const double a = pose.theta + cfg.spec.laser.angle(i);
      const auto t = agv::ray_circle(origin, {std::cos(a), std::sin(a)}, obstacle);
      scan[i] = t ? static_cast<float>(*t) : std::numeric_limits<float>::infinity();
    }
    const agv::Decision d = planner->decide(scan, pose, *path);
    if (!d.status.ok()) {
      std::fprintf(stderr, "tick %d: %s\n", tick, d.status.to_string().c_str());
      return 1;
    }
    if (tick % 10 == 0)
      std::printf("tick %2d  x %5.2f y %+5.2f  tentacle %2d  curvature %+6.3f  speed %.2f%s  (%.1f us)\n", tick, pose.x, pose.y,
                  d.tentacle, d.curvature, d.speed, d.shield_intervened ? "  shield" : "", d.timings.total_us);
    // The drive's job: follow the arc for 0.1 s (backwards when speed < 0).
    pose = agv::drive_arc(pose, d.curvature, d.speed * 0.1);
  }
  return 0;
}
