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
  }
  return grpc::StatusCode::INTERNAL;  // an unknown code is a bug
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
