#include "logs/scan_log.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "files/small_file.hpp"

namespace agv::logs {
namespace {

constexpr double kCarmenNoReturn = 80.0;  // [m]: CARMEN's max-range reading

// Whitespace- or comma-separated fields of one line.
std::vector<std::string> fields(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    const bool split = sep == ' ' ? (c == ' ' || c == '\t' || c == '\r') : (c == sep || c == '\r');
    if (split) {
      if (sep != ' ' || !cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty() || sep != ' ') out.push_back(cur);
  return out;
}

// A number, or nothing: "inf", "-inf" and "nan" are numbers here.
std::optional<double> number(const std::string& s) {
  if (s == "inf" || s == "+inf" || s == "Inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf" || s == "-Inf") return -std::numeric_limits<double>::infinity();
  if (s == "nan" || s == "NaN") return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

Status bad(const std::string& name, int line, const std::string& what) {
  return {StatusCode::invalid_argument, name + ":" + std::to_string(line) + ": " + what};
}

Result<RecordedScan> carmen_scan(const std::vector<std::string>& f, const std::string& name, int line, const ScanLogLimits& limits) {
  const auto n = f.size() > 1 ? number(f[1]) : std::nullopt;
  if (!n || *n != std::floor(*n) || *n < 1 || *n > limits.max_beams) return bad(name, line, "FLASER: the beam count is not a whole number in [1, " + std::to_string(limits.max_beams) + "]");
  const int beams = static_cast<int>(*n);
  if (beams != 180 && beams != 360 && beams != 361)
    return bad(name, line, "FLASER: " + std::to_string(beams) + " beams: CARMEN's geometry is known for 180, 360 and 361 only");
  if (f.size() < static_cast<std::size_t>(2 + beams + 6 + 1)) return bad(name, line, "FLASER: the line ends before its poses and timestamp");
  RecordedScan s;
  s.line = line;
  s.angle_min = -M_PI / 2;
  s.angle_increment = (beams == 180 ? 1.0 : 0.5) * M_PI / 180.0;
  s.range_min = 0.0;
  s.range_max = kCarmenNoReturn;
  s.ranges.resize(static_cast<std::size_t>(beams));
  for (int i = 0; i < beams; ++i) {
    const auto r = number(f[2 + i]);
    if (!r) return bad(name, line, "FLASER: range " + std::to_string(i) + " is not a number");
    s.ranges[i] = *r >= kCarmenNoReturn ? std::numeric_limits<float>::infinity() : static_cast<float>(*r);
  }
  const std::size_t p = 2 + beams;
  const auto ox = number(f[p + 3]), oy = number(f[p + 4]), ot = number(f[p + 5]), t = number(f[p + 6]);
  if (!ox || !oy || !ot || !t || !std::isfinite(*ox) || !std::isfinite(*oy) || !std::isfinite(*ot) || !std::isfinite(*t))
    return bad(name, line, "FLASER: the odometry pose or the timestamp is not a finite number");
  s.odometry = Pose2{*ox, *oy, *ot};
  s.stamp = *t;
  return s;
}

Result<RecordedScan> csv_scan(const std::vector<std::string>& f, std::size_t columns, const std::string& name, int line) {
  if (f.size() != columns) return bad(name, line, "has " + std::to_string(f.size()) + " columns, the header " + std::to_string(columns));
  RecordedScan s;
  s.line = line;
  double head[5];
  for (int k = 0; k < 5; ++k) {
    const auto v = number(f[k]);
    if (!v || !std::isfinite(*v)) return bad(name, line, "column " + std::to_string(k + 1) + " is not a finite number");
    head[k] = *v;
  }
  s.stamp = head[0], s.angle_min = head[1], s.angle_increment = head[2], s.range_min = head[3], s.range_max = head[4];
  s.ranges.resize(columns - 5);
  for (std::size_t i = 5; i < columns; ++i) {
    const auto r = number(f[i]);
    if (!r) return bad(name, line, "range " + std::to_string(i - 5) + " is not a number");
    s.ranges[i - 5] = static_cast<float>(*r);
  }
  return s;
}

}  // namespace

Result<std::vector<RecordedScan>> parse_scan_log(const std::string& text, const std::string& name, const ScanLogLimits& limits) {
  std::vector<RecordedScan> scans;
  std::istringstream in(text);
  std::string line;
  std::size_t csv_columns = 0;
  bool carmen = false;
  for (int no = 1; std::getline(in, line); ++no) {
    if (line.size() > limits.max_line) return bad(name, no, "line longer than " + std::to_string(limits.max_line) + " bytes");
    if (line.empty() || line[0] == '#') continue;
    if (!carmen && csv_columns == 0) {
      if (line.rfind("stamp,angle_min,angle_increment,range_min,range_max", 0) == 0) {
        csv_columns = fields(line, ',').size();
        if (csv_columns < 6 || csv_columns - 5 > static_cast<std::size_t>(limits.max_beams))
          return bad(name, no, "the header needs 1 to " + std::to_string(limits.max_beams) + " range columns");
        continue;
      }
      carmen = true;  // anything else: CARMEN messages, one per line
    }
    const std::vector<std::string> f = fields(line, csv_columns ? ',' : ' ');
    if (!csv_columns && (f.empty() || f[0] != "FLASER")) continue;
    auto s = csv_columns ? csv_scan(f, csv_columns, name, no) : carmen_scan(f, name, no, limits);
    if (!s.ok()) return s.status();
    if (scans.size() == limits.max_scans) return bad(name, no, "more than " + std::to_string(limits.max_scans) + " scans");
    scans.push_back(std::move(s).value());
  }
  if (scans.empty()) return Status{StatusCode::invalid_argument, name + ": no scans (FLASER lines, or a CSV with a stamp,angle_min,... header)"};
  return scans;
}

Result<std::vector<RecordedScan>> read_scan_log(const std::string& path, const ScanLogLimits& limits) {
  auto text = files::read_small_file(path, limits.max_bytes);
  if (!text.ok()) return text.status();
  return parse_scan_log(*text, path, limits);
}

}  // namespace agv::logs
