#include "files/small_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace agv::files {

Result<std::string> read_small_file(const std::string& path, std::uintmax_t limit) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) return Status{StatusCode::io_error, "no file '" + path + "'"};
  if (!fs::is_regular_file(path, ec)) return Status{StatusCode::io_error, "'" + path + "' is not a regular file"};
  if (fs::file_size(path, ec) > limit)
    return Status{StatusCode::out_of_range, path + ": larger than the limit of " + std::to_string(limit) + " bytes"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status{StatusCode::io_error, "cannot open '" + path + "'"};
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace agv::files
