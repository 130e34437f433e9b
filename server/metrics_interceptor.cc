#include "server/metrics_interceptor.h"

#include <chrono>
#include <string>

namespace affordance::server {
namespace {

using grpc::experimental::InterceptionHookPoints;

class MetricsInterceptor : public grpc::experimental::Interceptor {
 public:
  MetricsInterceptor(grpc::experimental::ServerRpcInfo* info, Metrics* metrics,
                     Heartbeat* heartbeat)
      : method_(info->method() ? info->method() : "unknown"),
        metrics_(metrics),
        heartbeat_(heartbeat) {}

  // A call that ends without sending a status (client gone) is counted as CANCELLED.
  ~MetricsInterceptor() override {
    if (started_ && !finished_) Finish(grpc::StatusCode::CANCELLED);
  }

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_INITIAL_METADATA) &&
        !started_) {
      started_ = true;
      start_ = std::chrono::steady_clock::now();
      metrics_->CallStarted();
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS) && started_ &&
        !finished_) {
      Finish(methods->GetSendStatus().error_code());
    }
    methods->Proceed();
  }

 private:
  void Finish(grpc::StatusCode code) {
    finished_ = true;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    metrics_->CallFinished(method_, code, seconds);
    heartbeat_->Touch();
  }

  const std::string method_;
  Metrics* metrics_;
  Heartbeat* heartbeat_;
  bool started_ = false, finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

grpc::experimental::Interceptor* MetricsInterceptorFactory::CreateServerInterceptor(
    grpc::experimental::ServerRpcInfo* info) {
  return new MetricsInterceptor(info, metrics_, heartbeat_.get());
}

}  // namespace affordance::server
