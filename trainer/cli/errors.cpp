#include "cli/errors.hpp"

#include <cstdio>

namespace agv::cli {

std::string printable(std::string_view text, std::size_t max) {
  std::string out;
  for (unsigned char c : text) {
    if (out.size() >= max) return out + "...";
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

int fail(const char* command, const std::string& message, int exit_code) {
  std::fprintf(stderr, "agv%s%s: %s\n", *command ? " " : "", command, printable(message).c_str());
  return exit_code;
}

int fail(const char* command, const Status& s, int exit_code) { return fail(command, s.message(), exit_code); }

}  // namespace agv::cli
