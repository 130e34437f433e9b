#include "server/health_service.h"

#include <chrono>

namespace affordance::server {

using grpc::health::v1::HealthCheckResponse;

HealthService::HealthService(std::set<std::string> services) : services_(std::move(services)) {}

void HealthService::SetServing(bool serving) {
  {
    std::lock_guard lock(mutex_);
    if (stopped_ || serving_ == serving) return;
    serving_ = serving;
    ++version_;
  }
  changed_.notify_all();
}

void HealthService::Stop() {
  {
    std::lock_guard lock(mutex_);
    serving_ = false;
    stopped_ = true;
    ++version_;
  }
  changed_.notify_all();
}

HealthService::ServingStatus HealthService::StatusOf(const std::string& service) const {
  if (!service.empty() && services_.count(service) == 0)
    return HealthCheckResponse::SERVICE_UNKNOWN;
  return serving_ ? HealthCheckResponse::SERVING : HealthCheckResponse::NOT_SERVING;
}

grpc::Status HealthService::Check(grpc::ServerContext*,
                                  const grpc::health::v1::HealthCheckRequest* request,
                                  HealthCheckResponse* response) {
  std::lock_guard lock(mutex_);
  const ServingStatus status = StatusOf(request->service());
  if (status == HealthCheckResponse::SERVICE_UNKNOWN) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, "unknown service " + request->service());
  }
  response->set_status(status);
  return grpc::Status::OK;
}

grpc::Status HealthService::Watch(grpc::ServerContext* context,
                                  const grpc::health::v1::HealthCheckRequest* request,
                                  grpc::ServerWriter<HealthCheckResponse>* writer) {
  std::unique_lock lock(mutex_);
  for (;;) {
    HealthCheckResponse response;
    response.set_status(StatusOf(request->service()));
    const unsigned sent = version_;
    const bool last = stopped_;
    lock.unlock();
    if (!writer->Write(response) || last) return grpc::Status::OK;
    lock.lock();
    // Wake for a change, and now and then to notice a client that went away.
    while (version_ == sent && !context->IsCancelled()) {
      changed_.wait_for(lock, std::chrono::milliseconds(200));
    }
    if (context->IsCancelled()) return grpc::Status::CANCELLED;
  }
}

}  // namespace affordance::server
