#pragma once
// Typed results at library boundaries: every fallible call returns a Status
// (code + message) or a Result<T> holding either a value or a Status.
// Modelled on ONNX Runtime's C API: nothing at a boundary throws.
#include <string>
#include <type_traits>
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

// A value, or the error that stopped it. E is Status or a type derived from
// it that adds a typed reason (ModelError). A Result never holds an OK
// status: built from one, it holds an `internal` error instead (a bug in the
// caller, reported rather than passed on as success without a value).
template <typename T, typename E = Status>
class Result {
  static_assert(std::is_base_of_v<Status, E>, "a Result's error type is a Status");

 public:
  Result(T value) : data_(std::move(value)) {}       // NOLINT: implicit by design
  Result(E error) : data_(std::move(error)) {         // NOLINT: implicit by design
    if (std::get<E>(data_).ok()) data_ = E(Status{StatusCode::internal, "a Result was built from an OK status"});
  }
  // A plain Status into a richer error type (E's default reason).
  template <typename S = E, typename = std::enable_if_t<!std::is_same_v<S, Status>>>
  Result(Status status) : Result(E(std::move(status))) {}  // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(data_); }
  const T& value() const& { return std::get<T>(data_); }
  T& value() & { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  Status status() const { return ok() ? Status::Ok() : Status(std::get<E>(data_)); }
  const E& error() const { return std::get<E>(data_); }  // only when !ok()

 private:
  std::variant<T, E> data_;
};

namespace detail {
inline const Status& status_of(const Status& s) { return s; }
template <typename T, typename E>
Status status_of(const Result<T, E>& r) { return r.status(); }
}  // namespace detail

}  // namespace agv

#define AGV_STATUS_CONCAT_INNER(a, b) a##b
#define AGV_STATUS_CONCAT(a, b) AGV_STATUS_CONCAT_INNER(a, b)

// Returns the error of `expr` (a Status or a Result) from the calling
// function, whose return type is a Status or a Result.
#define AGV_RETURN_IF_ERROR(expr)                                                              \
  do {                                                                                         \
    if (::agv::Status agv_status_ = ::agv::detail::status_of(expr); !agv_status_.ok()) return agv_status_; \
  } while (0)

// `lhs = value of expr` (a Result), or returns its error from the calling
// function. `lhs` may declare: AGV_ASSIGN_OR_RETURN(auto x, make_x());
#define AGV_ASSIGN_OR_RETURN(lhs, expr) AGV_ASSIGN_OR_RETURN_IMPL(AGV_STATUS_CONCAT(agv_result_, __LINE__), lhs, expr)
#define AGV_ASSIGN_OR_RETURN_IMPL(result, lhs, expr) \
  auto result = (expr);                              \
  if (!result.ok()) return result.error();           \
  lhs = std::move(result).value()
