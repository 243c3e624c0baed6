#include "run_agv.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <utility>

extern char** environ;

namespace agv::test {

CommandResult agv_exec(const std::vector<std::string>& args) {
  static int calls = 0;  // one pair of capture files per call: ctest runs tests in parallel processes
  const std::string base = std::string(AGV_TEST_TMP) + "/agv_exec_" + std::to_string(getpid()) + "_" + std::to_string(++calls);
  std::vector<std::string> argv_s{AGV_BIN};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, (base + ".out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (base + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  CommandResult r;
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, AGV_BIN, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return r;
  int status = 0;
  waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  for (auto [file, text] : {std::pair{base + ".out", &r.out}, std::pair{base + ".err", &r.err}}) {
    std::ifstream in(file);
    text->assign(std::istreambuf_iterator<char>(in), {});
    std::remove(file.c_str());
  }
  return r;
}

}  // namespace agv::test
