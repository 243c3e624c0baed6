#pragma once
// Files the tools write are written whole or not at all: a temporary name in
// the same folder, fsync, then rename, so a reader (or a run killed at any
// moment, even by SIGKILL) sees the old file or the new one, never half.
#include <string>
#include <string_view>

#include "agv/status.hpp"

namespace agv::files {

Status write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace agv::files
