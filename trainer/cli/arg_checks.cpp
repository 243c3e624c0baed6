#include "cli/arg_checks.hpp"

#include "config/yaml_section.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace agv::cli {

CLI::Validator seed_check() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (!config::parse_seed(s)) return std::string("a seed is ") + config::kSeedRange;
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
