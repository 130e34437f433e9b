#pragma once
// One log line per request: method, peer, status, duration, points.
#include <grpcpp/server_context.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <string>

#include "server/metrics.h"

namespace affordance::server {

class RequestLog {
 public:
  RequestLog(const char* method, const grpc::ServerContext* context)
      : method_(method), peer_(context->peer()), start_(std::chrono::steady_clock::now()) {}
  RequestLog(const RequestLog&) = delete;
  RequestLog& operator=(const RequestLog&) = delete;

  void set_points(std::size_t points) { points_ = points; }

  // Logs and passes the status through: `return log.Done(status);`.
  grpc::Status Done(grpc::Status status) {
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
            .count();
    const auto level = status.ok() ? spdlog::level::info : spdlog::level::warn;
    spdlog::log(level, "{} peer={} status={} ms={:.1f} points={}{}{}", method_, peer_,
                StatusCodeName(status.error_code()), ms, points_,
                status.ok() ? "" : " error=", status.error_message());
    return status;
  }

 private:
  const char* method_;
  std::string peer_;
  std::chrono::steady_clock::time_point start_;
  std::size_t points_ = 0;
};

}  // namespace affordance::server
