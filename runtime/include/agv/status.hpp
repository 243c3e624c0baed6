#pragma once
// Typed results at library boundaries: every fallible call returns a Status
// (code + message) or a Result<T> holding either a value or a Status.
// Modelled on ONNX Runtime's C API: nothing at a boundary throws.
#include <string>
#include <utility>
#include <variant>

namespace agv {

enum class StatusCode {
  ok = 0,
  invalid_argument,  // caller passed something malformed
  out_of_range,      // a value outside the documented range
  parse_error,       // bytes or text that do not parse
  unsupported,       // well-formed but not something we implement
  mismatch,          // two things that must agree do not
  io_error,          // a file could not be read or written
  internal,          // a bug: an invariant did not hold
};

const char* to_string(StatusCode code);

class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return {}; }

  bool ok() const { return code_ == StatusCode::ok; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "invalid_argument: message", for logs and CLI errors.
  std::string to_string() const;

 private:
  StatusCode code_ = StatusCode::ok;
  std::string message_;
};

template <typename T>
class Result {
 public:
  Result(T value) : data_(std::move(value)) {}          // NOLINT: implicit by design
  Result(Status status) : data_(std::move(status)) {}   // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(data_); }
  const T& value() const& { return std::get<T>(data_); }
  T& value() & { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  Status status() const { return ok() ? Status::Ok() : std::get<Status>(data_); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace agv
