#pragma once
// The one place where core::StatusCode becomes a grpc::StatusCode. Handlers call ToGrpcStatus
// exactly once, on the way out.
#include <grpcpp/support/status.h>

#include "core/status.h"

namespace affordance::server {

grpc::StatusCode ToGrpcCode(core::StatusCode code);
grpc::Status ToGrpcStatus(const core::Status& status);

}  // namespace affordance::server
