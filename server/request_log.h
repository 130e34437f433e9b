#pragma once
// One log line per request: method, peer, status, duration, points. Client text in the error
// message is escaped (core/util/printable.h), so no request can forge or flood a log line.
// Refusals a client can repeat at will (authentication failures, overload) are rate-limited:
// at most LogThrottle::kBurst lines per window, then one line saying how many were left out.
#include <grpcpp/server_context.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

#include "core/util/printable.h"
#include "server/metrics.h"
#include "server/peer_name.h"
#include "server/status_mapping.h"

namespace affordance::server {

class LogThrottle {
 public:
  static constexpr int kBurst = 20;
  static constexpr std::chrono::seconds kWindow{10};

  // True when this line may be logged; logs the summary of the previous window when it ends.
  bool Admit() {
    std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (now - window_start_ >= kWindow) {
      if (suppressed_ > 0) {
        spdlog::warn("{} refused requests (authentication, overload) not logged in the last {} s",
                     suppressed_, kWindow.count());
      }
      window_start_ = now;
      logged_ = 0;
      suppressed_ = 0;
    }
    if (logged_ < kBurst) {
      ++logged_;
      return true;
    }
    ++suppressed_;
    return false;
  }

  static LogThrottle& Refusals() {
    static LogThrottle throttle;
    return throttle;
  }

 private:
  std::mutex mutex_;
  std::chrono::steady_clock::time_point window_start_{};
  int logged_ = 0;
  std::uint64_t suppressed_ = 0;
};

class RequestLog {
 public:
  RequestLog(const char* method, const grpc::ServerContext* context)
      : method_(method), peer_(PeerOf(*context)), start_(std::chrono::steady_clock::now()) {}
  RequestLog(const RequestLog&) = delete;
  RequestLog& operator=(const RequestLog&) = delete;

  void set_points(std::size_t points) { points_ = points; }

  // Logs and passes the status through: `return log.Done(status);`.
  grpc::Status Done(grpc::Status status) {
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
            .count();
    const grpc::StatusCode code = status.error_code();
    const bool repeatable = code == grpc::StatusCode::UNAUTHENTICATED ||
                            code == grpc::StatusCode::PERMISSION_DENIED ||
                            code == grpc::StatusCode::RESOURCE_EXHAUSTED;
    if (repeatable && !LogThrottle::Refusals().Admit()) return status;
    const auto level = status.ok() ? spdlog::level::info : spdlog::level::warn;
    spdlog::log(level, "{} peer={} status={} ms={:.1f} points={}{}{}", method_, peer_,
                GrpcCodeName(code), ms, points_, status.ok() ? "" : " error=",
                core::Printable(status.error_message(), 512, /*escape_backslash=*/false));
    return status;
  }

 private:
  const char* method_;
  std::string peer_;
  std::chrono::steady_clock::time_point start_;
  std::size_t points_ = 0;
};

}  // namespace affordance::server
