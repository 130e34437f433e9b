#pragma once
// The answers that tell a retrying client what to do (gRPC's `grpc-retry-pushback-ms` trailer).
#include <grpcpp/server_context.h>

#include "core/status.h"

namespace affordance::server {

// Overload: RESOURCE_EXHAUSTED before any work was done (so any call may be retried), with a
// pushback so that clients with a retry policy wait kRetryPushbackMs before they try again.
constexpr int kRetryPushbackMs = 200;
grpc::Status Busy(grpc::ServerContext* context);

// A handler's Status as gRPC's (server/status_mapping.h); a RESOURCE_EXHAUSTED that is not
// overload (a cloud over the limits) tells retrying clients not to retry.
grpc::Status WithRetryHint(grpc::ServerContext* context, const core::Status& status);

}  // namespace affordance::server
