#pragma once
// Running the real `agv` binary from a test: exactly these arguments, no
// shell in between (names holding quotes, semicolons or control characters
// reach the program as they are), stdout and stderr captured.
#include <string>
#include <vector>

namespace agv::test {

struct CommandResult {
  int exit_code = -1;  // -1: did not exit normally (a crash)
  std::string out;
  std::string err;
};

CommandResult agv_exec(const std::vector<std::string>& args);

}  // namespace agv::test
