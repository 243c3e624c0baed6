// libFuzzer target for the recorded-scan reader (CARMEN logs, LaserScan CSV):
// arbitrary text must give scans or a status, never a crash, a hang or an
// unbounded allocation.
#include <cstddef>
#include <cstdint>
#include <string>

#include "logs/scan_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  agv::logs::ScanLogLimits limits;
  limits.max_scans = 1000;  // the fuzzer's inputs are small; so is what they may ask for
  (void)agv::logs::parse_scan_log(std::string(reinterpret_cast<const char*>(data), size), "fuzz.clf", limits);
  return 0;
}
