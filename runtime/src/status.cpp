#include "agv/status.hpp"

namespace agv {

const char* to_string(StatusCode code) {
  switch (code) {
    case StatusCode::ok: return "ok";
    case StatusCode::invalid_argument: return "invalid_argument";
    case StatusCode::out_of_range: return "out_of_range";
    case StatusCode::parse_error: return "parse_error";
    case StatusCode::unsupported: return "unsupported";
    case StatusCode::mismatch: return "mismatch";
    case StatusCode::io_error: return "io_error";
    case StatusCode::internal: return "internal";
  }
  return "unknown";
}

std::string Status::to_string() const {
  if (ok()) return "ok";
  return std::string(agv::to_string(code_)) + ": " + message_;
}

}  // namespace agv
