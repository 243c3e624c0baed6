#pragma once
// Reading a small input file whole (a scenario, a config): refused when it is
// missing, not a regular file (/dev/zero, a folder, a pipe) or larger than
// `limit` bytes, before a byte is read, so no input file can hang or exhaust
// a tool.
#include <cstdint>
#include <string>

#include "agv/status.hpp"

namespace agv::files {

Result<std::string> read_small_file(const std::string& path, std::uintmax_t limit);

}  // namespace agv::files
