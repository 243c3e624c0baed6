#include "cli/arg_checks.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace agv::cli {

CLI::Validator seed_check() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        bool digits = !s.empty() && s.size() <= 20;
        for (char c : s) digits = digits && c >= '0' && c <= '9';
        errno = 0;
        if (digits) (void)std::strtoull(s.c_str(), nullptr, 10);
        if (!digits || errno == ERANGE) return "a seed is a whole number in [0, 18446744073709551615]";
        return {};
      },
      "SEED");
}

CLI::Validator finite_positive() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0' || !std::isfinite(v) || !(v > 0)) return "must be a finite number above 0";
        return {};
      },
      "POSITIVE");
}

}  // namespace agv::cli
