#pragma once
// The one place where core::StatusCode becomes a grpc::StatusCode. Handlers call ToGrpcStatus
// exactly once, on the way out.
#include <grpcpp/support/status.h>

#include "core/status.h"

namespace affordance::server {

grpc::StatusCode ToGrpcCode(core::StatusCode code);
grpc::Status ToGrpcStatus(const core::Status& status);
// The canonical name of a gRPC code, from core::StatusCodeName (the one table of names).
const char* GrpcCodeName(grpc::StatusCode code);

}  // namespace affordance::server
