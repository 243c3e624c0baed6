#include "files/data_dir.hpp"

#include <cstdlib>
#include <filesystem>

namespace agv::files {

std::string data_dir() {
  if (const char* env = std::getenv("AGV_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "share/agv-tentacle";  // relative to the working folder, as a last resort
  return (exe.parent_path().parent_path() / "share" / "agv-tentacle").string();
}

std::string data_path(const std::string& relative) { return data_dir() + "/" + relative; }

}  // namespace agv::files
