#include "agv/tentacles.hpp"

#include <string>

namespace agv {

Status TentacleFamily::validate() const {
  if (n < 3 || n % 2 == 0 || n > 255)
    return {StatusCode::invalid_argument, "tentacle count n must be odd and in [3, 255], got " + std::to_string(n)};
  if (!(r_min > 0.0) || !std::isfinite(r_min))
    return {StatusCode::invalid_argument, "R_min must be positive and finite"};
  if (!(rho > 1.0) || !std::isfinite(rho))
    return {StatusCode::invalid_argument, "rho must be > 1 and finite"};
  return Status::Ok();
}

}  // namespace agv
