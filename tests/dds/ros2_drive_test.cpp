// agv drive --ros2 against a separate DDS participant that plays a ROS 2
// robot, speaking only the ROS 2 types (proto/ros2.idl) on rt/ topics: it
// publishes LaserScan (from the simulator's laser), Odometry and a Path, and
// drives the simulated AGV with the Twists it receives. The robot must pass
// the obstacle and, when its scans stop, be told to stop within 0.3 s; a
// signed model pushed over agv/policy while it drives is taken.
#include <gtest/gtest.h>
#include <signal.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "ros2/ros2_topics.hpp"
#include "sim/environment.hpp"
#include "sim/scenario.hpp"

namespace agv {
namespace {

using Clock = std::chrono::steady_clock;

// An `agv` process (stdout to `out`), ended with SIGTERM by stop() or when
// this goes out of scope.
struct Process {
  pid_t pid = -1;
  Process(std::vector<std::string> args, const std::string& out) {
    pid = fork();
    if (pid == 0) {
      const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      std::vector<char*> argv{const_cast<char*>(AGV_BIN)};
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(AGV_BIN, argv.data());
      _exit(127);
    }
  }
  // Waits for it to end by itself, at most `seconds`.
  int wait(double seconds) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    while (pid > 0 && Clock::now() < deadline) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return stop();
  }
  int stop() {
    if (pid <= 0) return -1;
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  ~Process() { stop(); }
};

builtin_interfaces_msg_dds__Time_ stamp_of(double t) { return {static_cast<std::int32_t>(t), static_cast<std::uint32_t>((t - std::floor(t)) * 1e9)}; }

struct Robot {
  dds::Entity participant;
  dds::Endpoint scan, odom, plan, cmd;
  std::vector<float> ranges;
  std::vector<geometry_msgs_msg_dds__PoseStamped_> poses;
  char frame[5] = "odom", base[10] = "base_link", laser[6] = "laser";

  static Robot open(int domain) {
    Robot r;
    r.participant = std::move(dds::make_participant(domain)).value();
    r.scan = std::move(ros2::open(r.participant, &sensor_msgs_msg_dds__LaserScan__desc, "/scan", ros2::Profile::sensor_data, dds::Role::writer)).value();
    r.odom = std::move(ros2::open(r.participant, &nav_msgs_msg_dds__Odometry__desc, "/odom", ros2::Profile::default_, dds::Role::writer)).value();
    r.plan = std::move(ros2::open(r.participant, &nav_msgs_msg_dds__Path__desc, "/plan", ros2::Profile::default_, dds::Role::writer)).value();
    r.cmd = std::move(ros2::open(r.participant, &geometry_msgs_msg_dds__Twist__desc, "/cmd_vel", ros2::Profile::default_, dds::Role::reader)).value();
    return r;
  }
  void publish_scan(sim::Environment& env, double t) {
    const LaserConfig& l = env.config().laser;
    ranges.resize(static_cast<std::size_t>(l.beams));
    env.scan(ranges);
    sensor_msgs_msg_dds__LaserScan_ m{};
    m.header.stamp = stamp_of(t);
    m.header.frame_id = laser;
    m.angle_min = static_cast<float>(l.angle_min), m.angle_max = static_cast<float>(l.angle_max);
    m.angle_increment = static_cast<float>((l.angle_max - l.angle_min) / (l.beams - 1));
    m.range_min = static_cast<float>(l.range_min), m.range_max = static_cast<float>(l.range_max);
    m.ranges._buffer = ranges.data(), m.ranges._length = m.ranges._maximum = static_cast<std::uint32_t>(ranges.size());
    dds_write(scan.entity.get(), &m);
  }
  void publish_odometry(const sim::Environment& env, double t) {
    nav_msgs_msg_dds__Odometry_ m{};
    m.header.stamp = stamp_of(t);
    m.header.frame_id = frame;
    m.child_frame_id = base;
    m.pose.pose.position = {env.pose().x, env.pose().y, 0.0};
    m.pose.pose.orientation = ros2::quaternion_of(env.pose().theta);
    m.twist.twist.linear.x = env.speed();
    dds_write(odom.entity.get(), &m);
  }
  void publish_plan(const sim::Environment& env, double t) {
    poses.clear();
    for (double s = 0.0; s <= env.path().length(); s += 0.5) {
      geometry_msgs_msg_dds__PoseStamped_ p{};
      p.header.frame_id = frame;
      const Vec2 q = env.path().point_at(s);
      p.pose.position = {q.x, q.y, 0.0};
      p.pose.orientation = ros2::quaternion_of(0.0);
      poses.push_back(p);
    }
    nav_msgs_msg_dds__Path_ m{};
    m.header.stamp = stamp_of(t);
    m.header.frame_id = frame;
    m.poses._buffer = poses.data(), m.poses._length = m.poses._maximum = static_cast<std::uint32_t>(poses.size());
    dds_write(plan.entity.get(), &m);
  }
  // The newest Twist received, if any came.
  std::optional<geometry_msgs_msg_dds__Twist_> take_twist() {
    std::optional<geometry_msgs_msg_dds__Twist_> last;
    dds::take_each<geometry_msgs_msg_dds__Twist_, 32>(cmd.entity, [&](const geometry_msgs_msg_dds__Twist_& t) { last = t; });
    return last;
  }
};

TEST(Ros2Drive, ARobotSpeakingOnlyRos2TypesPassesTheObstacleAndStopsWhenItsScansGoStale) {
  setenv("CYCLONEDDS_URI", "file://" AGV_PROTO_DIR "/cyclonedds-loopback.xml", 1);
  const int domain = 101 + (getpid() * 11) % 10;  // its own range (tests/CMakeLists.txt)
  auto sc = sim::parse_scenario("aisle_width: 2.0\npath: [[0, 0], [14, 0]]\nstart: {x: 0.5, y: 0}\nobstacles:\n  - {x: 3.0, y: -0.35, r: 0.45}\n");
  ASSERT_TRUE(sc.ok());
  auto env = sim::Environment::create(*sc, {});
  ASSERT_TRUE(env.ok());
  Robot robot = Robot::open(domain);
  // The node trusts a key; a model signed with it is pushed while it drives.
  const std::string dir = ::testing::TempDir() + "/ros2_drive_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  ASSERT_EQ(Process({"keygen", "--out", dir + "/k"}, "/dev/null").wait(30), 0);
  ASSERT_EQ(Process({"onnx", "stamp", AGV_PROTO_DIR "/../models/agv_actor.onnx", "--out", dir + "/v100.onnx", "--version", "100", "--force"},
                    "/dev/null").wait(120), 0);
  const std::string d = std::to_string(domain);
  Process node({"drive", "--ros2", "--domain", d, "--seconds", "60", "--trust", dir + "/k.pub", "--json"}, dir + "/drive.jsonl");
  Process push({"push", dir + "/v100.onnx", "--key", dir + "/k.key", "--domain", d, "--wait", "14", "--min-vehicles", "1"}, "/dev/null");

  const auto start = Clock::now();
  auto t = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  geometry_msgs_msg_dds__Twist_ cmd{};
  bool moved = false;
  auto next = Clock::now();
  while (t() < 40.0 && env->pose().x < 5.0 && env->outcome() == sim::Outcome::running) {
    next += std::chrono::milliseconds(100);
    std::this_thread::sleep_until(next);
    if (auto tw = robot.take_twist()) cmd = *tw;
    const double v = cmd.linear.x;
    moved = moved || v > 0.0;
    env->step(v > 1e-6 ? cmd.angular.z / v : 0.0, v);  // the robot drives what it was told
    robot.publish_odometry(*env, t());
    robot.publish_scan(*env, t());
    if (static_cast<int>(t() * 10) % 10 == 0) robot.publish_plan(*env, t());  // once a second: the node may join late
  }
  EXPECT_TRUE(moved) << "the node never commanded a speed";
  EXPECT_NE(env->outcome(), sim::Outcome::collision) << "it drove into the obstacle";
  EXPECT_GE(env->pose().x, 5.0) << "it did not pass the obstacle at x = 3 within 40 s";

  // Scans stop; odometry goes on. A zero Twist must come within 0.3 s (0.2 s
  // of silence, plus this loop's 50 ms polling and the node's 10 ms).
  const double last_scan = t();
  double zero_at = -1.0;
  while (t() < last_scan + 2.0 && zero_at < 0.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    robot.publish_odometry(*env, t());
    if (auto tw = robot.take_twist(); tw && tw->linear.x == 0.0 && tw->angular.z == 0.0) zero_at = t();
  }
  ASSERT_GE(zero_at, 0.0) << "no zero Twist after the scans stopped";
  EXPECT_EQ(push.wait(20), 0) << "the node did not take the signed model pushed while it drove";
  EXPECT_LE(zero_at - last_scan, 0.30);
  RecordProperty("stop_after_stale_s", std::to_string(zero_at - last_scan));
  EXPECT_EQ(node.stop(), 0);
}

}  // namespace
}  // namespace agv
