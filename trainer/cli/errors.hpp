#pragma once
// How every subcommand reports bad input: one line on stderr, "agv CMD:
// message", exit code 2. Names from the command line and from files reach the
// terminal escaped (no control characters, so no terminal escape sequences)
// and cut when very long.
#include <string>
#include <string_view>

#include "agv/status.hpp"

namespace agv::cli {

// `text` with control characters as \xNN and at most `max` bytes (then "...").
std::string printable(std::string_view text, std::size_t max = 400);

// Prints "agv <command>: <message>" ("agv: <message>" for an empty command)
// and returns `exit_code`.
int fail(const char* command, const Status& s, int exit_code = 2);
int fail(const char* command, const std::string& message, int exit_code = 2);

}  // namespace agv::cli
