#include "agv/config_check.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace agv {

Status check_in_range(std::string_view name, double value, double lo, double hi) {
  if (std::isfinite(value) && value >= lo && value <= hi) return Status::Ok();
  char range[96];
  std::snprintf(range, sizeof range, " %.9g is outside [%.9g, %.9g]", value, lo, hi);
  return {StatusCode::invalid_argument, std::string(name) + range};
}

Status check_in_range(std::initializer_list<RangeCheck> checks) {
  for (const RangeCheck& c : checks)
    if (Status s = check_in_range(c.name, c.value, c.lo, c.hi); !s.ok()) return s;
  return Status::Ok();
}

}  // namespace agv
