#pragma once
// A gRPC server interceptor that feeds Metrics (calls by method and code, latency, in flight)
// and touches the watchdog heartbeat whenever a call finishes. It observes every service
// (health and reflection too) and never changes a call.
#include <grpcpp/support/server_interceptor.h>

#include <memory>

#include "server/metrics.h"
#include "server/notify.h"

namespace affordance::server {

class MetricsInterceptorFactory : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  MetricsInterceptorFactory(Metrics* metrics, std::shared_ptr<Heartbeat> heartbeat)
      : metrics_(metrics), heartbeat_(std::move(heartbeat)) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;

 private:
  Metrics* metrics_;
  std::shared_ptr<Heartbeat> heartbeat_;
};

}  // namespace affordance::server
