#include "server/retry_hints.h"

#include <string>

#include "server/status_mapping.h"

namespace affordance::server {

grpc::Status Busy(grpc::ServerContext* context) {
  context->AddTrailingMetadata("grpc-retry-pushback-ms", std::to_string(kRetryPushbackMs));
  return grpc::Status(
      grpc::StatusCode::RESOURCE_EXHAUSTED,
      "too many requests in flight; retry in " + std::to_string(kRetryPushbackMs) + " ms");
}

grpc::Status WithRetryHint(grpc::ServerContext* context, const core::Status& status) {
  if (status.code() == core::StatusCode::kResourceExhausted) {
    context->AddTrailingMetadata("grpc-retry-pushback-ms", "-1");
  }
  return ToGrpcStatus(status);
}

}  // namespace affordance::server
