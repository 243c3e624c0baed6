#include "files/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

namespace agv::files {

Status write_file_atomic(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return {StatusCode::io_error, "cannot create '" + tmp + "'"};
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) {
      ::close(fd);
      std::remove(tmp.c_str());
      return {StatusCode::io_error, "cannot write '" + tmp + "'"};
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    std::remove(tmp.c_str());
    return {StatusCode::io_error, "cannot flush '" + tmp + "'"};
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return {StatusCode::io_error, "cannot rename '" + tmp + "' to '" + path + "'"};
  return Status::Ok();
}

}  // namespace agv::files
