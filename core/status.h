#pragma once
// Errors as values at the core boundary (leveldb-style). The core never logs and never exits;
// adapters map StatusCode to their wire codes in one place (server/status_mapping.cc).
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace affordance::core {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // malformed or degenerate input, bad options
  kNotFound,            // unknown id / label / file
  kResourceExhausted,   // limits exceeded (points, bytes, work in flight)
  kFailedPrecondition,  // the system is not in a state to do it (e.g. no Kinect)
  kUnavailable,         // transient: device lost, shutting down
  kCancelled,           // the caller gave up
  kDeadlineExceeded,    // ran out of time
  kDataLoss,            // stored data is corrupt (checksum)
  kInternal,            // a bug
  // The rest of gRPC's canonical codes, so that an adapter (the CLI reading a daemon's answer)
  // can carry any of them as a Status and name it with StatusCodeName.
  kUnknown,
  kAlreadyExists,
  kPermissionDenied,  // authenticated but not allowed (a read-only token writing)
  kAborted,
  kOutOfRange,
  kUnimplemented,
  kUnauthenticated,  // no or a wrong credential
};

// The canonical name of `code` ("INVALID_ARGUMENT"), the one table of status code names.
const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }
  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "INVALID_ARGUMENT: message"
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgument(std::string m) {
  return {StatusCode::kInvalidArgument, std::move(m)};
}
inline Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status ResourceExhausted(std::string m) {
  return {StatusCode::kResourceExhausted, std::move(m)};
}
inline Status FailedPrecondition(std::string m) {
  return {StatusCode::kFailedPrecondition, std::move(m)};
}
inline Status Unavailable(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
inline Status Cancelled(std::string m) { return {StatusCode::kCancelled, std::move(m)}; }
inline Status DeadlineExceeded(std::string m) {
  return {StatusCode::kDeadlineExceeded, std::move(m)};
}
inline Status DataLoss(std::string m) { return {StatusCode::kDataLoss, std::move(m)}; }
inline Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

namespace internal {
// Prints "StatusOr::value() on an error: <status>" to stderr and aborts. Reading the value of a
// StatusOr that holds an error is a bug in the caller; it fails loudly instead of reading
// uninitialised memory.
[[noreturn]] void DieOnBadValueAccess(const Status& status);
}  // namespace internal

// A value or the Status that explains why there is none. Constructing from an OK Status is a bug
// and yields kInternal. value(), operator* and operator-> on an error abort with the status
// (internal::DieOnBadValueAccess); test ok() first, or use AFF_ASSIGN_OR_RETURN.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}         // NOLINT: implicit by design
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT
    if (status_.ok()) status_ = Internal("StatusOr constructed from OK status without a value");
  }
  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  const T& value() const& { return Checked(), *value_; }
  T& value() & { return Checked(), *value_; }
  T&& value() && { return Checked(), std::move(*value_); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  void Checked() const {
    if (!value_.has_value()) internal::DieOnBadValueAccess(status_);
  }

  Status status_;
  std::optional<T> value_;
};

}  // namespace affordance::core

// Returns the Status of `expr` (a Status) from the enclosing function when it is an error.
#define AFF_RETURN_IF_ERROR(expr)                    \
  do {                                               \
    ::affordance::core::Status aff_status_ = (expr); \
    if (!aff_status_.ok()) return aff_status_;       \
  } while (0)

// `AFF_ASSIGN_OR_RETURN(auto cloud, ReadCloud(...));` evaluates the StatusOr once; on an error
// returns its Status from the enclosing function, else moves the value into the declaration (or
// an existing lvalue).
#define AFF_ASSIGN_OR_RETURN(lhs, expr) \
  AFF_ASSIGN_OR_RETURN_IMPL_(AFF_STATUS_CONCAT_(aff_statusor_, __LINE__), lhs, expr)
#define AFF_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, expr) \
  auto statusor = (expr);                               \
  if (!statusor.ok()) return statusor.status();         \
  lhs = std::move(statusor).value()
#define AFF_STATUS_CONCAT_(a, b) AFF_STATUS_CONCAT_INNER_(a, b)
#define AFF_STATUS_CONCAT_INNER_(a, b) a##b
