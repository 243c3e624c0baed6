#pragma once
// Checks for numbers given on the command line, for what an option's C++
// type would otherwise take silently: a NaN or infinite duration (which
// never ends, or ends at once), a negative or too large seed (wrapped or
// clamped to 2^64 - 1).
#include <CLI/CLI.hpp>

namespace agv::cli {

// A whole number in [0, 2^64 - 1], written in digits.
CLI::Validator seed_check();
// A finite number > 0 (seconds, minutes).
CLI::Validator finite_positive();

}  // namespace agv::cli
