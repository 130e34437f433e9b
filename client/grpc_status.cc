#include "client/grpc_status.h"

namespace affordance::client {

core::StatusCode FromGrpcCode(grpc::StatusCode code) {
  using C = core::StatusCode;
  switch (code) {
    case grpc::StatusCode::OK:
      return C::kOk;
    case grpc::StatusCode::CANCELLED:
      return C::kCancelled;
    case grpc::StatusCode::UNKNOWN:
      return C::kUnknown;
    case grpc::StatusCode::INVALID_ARGUMENT:
      return C::kInvalidArgument;
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return C::kDeadlineExceeded;
    case grpc::StatusCode::NOT_FOUND:
      return C::kNotFound;
    case grpc::StatusCode::ALREADY_EXISTS:
      return C::kAlreadyExists;
    case grpc::StatusCode::PERMISSION_DENIED:
      return C::kPermissionDenied;
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return C::kResourceExhausted;
    case grpc::StatusCode::FAILED_PRECONDITION:
      return C::kFailedPrecondition;
    case grpc::StatusCode::ABORTED:
      return C::kAborted;
    case grpc::StatusCode::OUT_OF_RANGE:
      return C::kOutOfRange;
    case grpc::StatusCode::UNIMPLEMENTED:
      return C::kUnimplemented;
    case grpc::StatusCode::INTERNAL:
      return C::kInternal;
    case grpc::StatusCode::UNAVAILABLE:
      return C::kUnavailable;
    case grpc::StatusCode::DATA_LOSS:
      return C::kDataLoss;
    case grpc::StatusCode::UNAUTHENTICATED:
      return C::kUnauthenticated;
    default:
      return C::kUnknown;
  }
}

core::Status FromGrpc(const grpc::Status& status) {
  if (status.ok()) return core::Status::Ok();
  return core::Status(FromGrpcCode(status.error_code()), status.error_message());
}

}  // namespace affordance::client
