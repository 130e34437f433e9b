#pragma once
// grpc.health.v1.Health, served by the daemon itself instead of gRPC's default implementation:
// that one answers SERVING from the moment the server starts until it is told otherwise, so a
// probe could see SERVING while the knowledge base is still loading. This one starts at
// NOT_SERVING and says SERVING only once SetServing(true) is called.
//
// Services known: "" (the whole daemon) and every name given to the constructor (the
// affordance.v1 service); others get NOT_FOUND from Check and SERVICE_UNKNOWN from Watch, as
// the protocol asks.
#include <condition_variable>
#include <mutex>
#include <set>
#include <string>

#include "grpc/health/v1/health.grpc.pb.h"

namespace affordance::server {

class HealthService final : public grpc::health::v1::Health::Service {
 public:
  explicit HealthService(std::set<std::string> services);

  // Every known service at once (the daemon serves them all or none).
  void SetServing(bool serving);
  // Ends every Watch stream (their last message is the current status) and any new one at once;
  // the daemon calls this before it shuts the server down.
  void Stop();

  grpc::Status Check(grpc::ServerContext* context,
                     const grpc::health::v1::HealthCheckRequest* request,
                     grpc::health::v1::HealthCheckResponse* response) override;
  grpc::Status Watch(grpc::ServerContext* context,
                     const grpc::health::v1::HealthCheckRequest* request,
                     grpc::ServerWriter<grpc::health::v1::HealthCheckResponse>* writer) override;

 private:
  using ServingStatus = grpc::health::v1::HealthCheckResponse::ServingStatus;
  ServingStatus StatusOf(const std::string& service) const;  // caller holds mutex_

  const std::set<std::string> services_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  bool serving_ = false;
  bool stopped_ = false;
  unsigned version_ = 0;  // bumped by every change, so that Watch sends each once
};

}  // namespace affordance::server
