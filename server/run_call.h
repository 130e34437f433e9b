#pragma once
// AffordanceService::RunCall, the path every admission-controlled handler takes (included by the
// files that define handlers): authorization, admission, the engine's serving check, the work,
// then Status -> gRPC code with a retry hint, logged once.
#include "server/affordance_service.h"
#include "server/request_log.h"
#include "server/retry_hints.h"

namespace affordance::server {

template <typename Work>
grpc::Status AffordanceService::RunCall(const char* method, Access access,
                                        grpc::ServerContext* context, Work&& work) {
  RequestLog log(method, context);
  const CallPermit permit = EnterCall(guard_, context, method, access);
  if (!permit.ok()) return log.Done(permit.status());
  auto ticket = admission_.TryEnter();
  if (!ticket) return log.Done(Busy(context));
  std::size_t points = 0;
  core::Status status = engine_->CheckServing();
  if (status.ok()) status = work(&points);
  log.set_points(points);
  if (status.code() == core::StatusCode::kCancelled) {
    if (engine_->stopping()) {
      status = core::Unavailable("the daemon is shutting down");
    } else if (context->deadline() <= std::chrono::system_clock::now()) {
      status = core::DeadlineExceeded("deadline exceeded: " + status.message());
    }
  }
  return log.Done(WithRetryHint(context, status));
}

}  // namespace affordance::server
