#pragma once
// Recorded laser scans, for replaying real sensors through the planner
// (`agv replay`). Two formats, told apart by their first data line:
//
// - CARMEN logs: `FLASER n r_1 .. r_n x y theta odom_x odom_y odom_theta
//   ipc_timestamp host logger_timestamp`. The beam geometry is implicit, as
//   CARMEN's reader assumes: the first beam at -90 deg, counter-clockwise;
//   n = 180: 1 deg steps, n = 360 or 361: 0.5 deg. Readings >= 80 m are no
//   return. Other message types (ODOM, PARAM, RLASER, ...) are skipped.
// - CSV of sensor_msgs/LaserScan fields: a header line starting
//   `stamp,angle_min,angle_increment,range_min,range_max` followed by one
//   column per range; then a row per scan (`inf` and `nan` allowed).
//
// Untrusted input: lines, beams and scans are bounded, and every refusal
// names the file's line.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "agv/geometry.hpp"
#include "agv/status.hpp"

namespace agv::logs {

struct RecordedScan {
  double stamp = -1.0;  // [s]
  double angle_min = 0.0, angle_increment = 0.0;
  double range_min = 0.0, range_max = 0.0;
  std::vector<float> ranges;
  std::optional<Pose2> odometry;  // where the robot's odometry put it (CARMEN)
  int line = 0;                   // in the file, for messages
};

struct ScanLogLimits {
  std::uintmax_t max_bytes = 1ull << 30;
  std::size_t max_line = 1u << 20;  // bytes
  int max_beams = 65536;
  std::size_t max_scans = 1000000;
};

Result<std::vector<RecordedScan>> read_scan_log(const std::string& path, const ScanLogLimits& limits = {});
// The same from text, `name` for messages.
Result<std::vector<RecordedScan>> parse_scan_log(const std::string& text, const std::string& name, const ScanLogLimits& limits = {});

}  // namespace agv::logs
