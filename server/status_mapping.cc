#include "server/status_mapping.h"

#include <spdlog/spdlog.h>

namespace affordance::server {

grpc::StatusCode ToGrpcCode(core::StatusCode code) {
  using C = core::StatusCode;
  switch (code) {
    case C::kOk:
      return grpc::StatusCode::OK;
    case C::kInvalidArgument:
      return grpc::StatusCode::INVALID_ARGUMENT;
    case C::kNotFound:
      return grpc::StatusCode::NOT_FOUND;
    case C::kResourceExhausted:
      return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case C::kFailedPrecondition:
      return grpc::StatusCode::FAILED_PRECONDITION;
    case C::kUnavailable:
      return grpc::StatusCode::UNAVAILABLE;
    case C::kCancelled:
      return grpc::StatusCode::CANCELLED;
    case C::kDeadlineExceeded:
      return grpc::StatusCode::DEADLINE_EXCEEDED;
    case C::kDataLoss:
      return grpc::StatusCode::DATA_LOSS;
    case C::kInternal:
      return grpc::StatusCode::INTERNAL;
    case C::kUnknown:
      return grpc::StatusCode::UNKNOWN;
    case C::kAlreadyExists:
      return grpc::StatusCode::ALREADY_EXISTS;
    case C::kPermissionDenied:
      return grpc::StatusCode::PERMISSION_DENIED;
    case C::kAborted:
      return grpc::StatusCode::ABORTED;
    case C::kOutOfRange:
      return grpc::StatusCode::OUT_OF_RANGE;
    case C::kUnimplemented:
      return grpc::StatusCode::UNIMPLEMENTED;
    case C::kUnauthenticated:
      return grpc::StatusCode::UNAUTHENTICATED;
  }
  return grpc::StatusCode::INTERNAL;  // an unknown code is a bug
}

const char* GrpcCodeName(grpc::StatusCode code) {
  for (int c = 0; c <= static_cast<int>(core::StatusCode::kUnauthenticated); ++c) {
    const auto core_code = static_cast<core::StatusCode>(c);
    if (ToGrpcCode(core_code) == code) return core::StatusCodeName(core_code);
  }
  return core::StatusCodeName(core::StatusCode::kUnknown);
}

grpc::Status ToGrpcStatus(const core::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  if (status.code() == core::StatusCode::kInternal ||
      status.code() == core::StatusCode::kDataLoss) {
    // The detail (SQL, file names) is for the operator's log, not for the client.
    spdlog::error("{}: {}", core::StatusCodeName(status.code()), status.message());
    return grpc::Status(ToGrpcCode(status.code()),
                        "the daemon failed internally; the details are in its log (journalctl "
                        "-u affordanced); retry, and report it with the log if it persists");
  }
  return grpc::Status(ToGrpcCode(status.code()), status.message());
}

}  // namespace affordance::server
