#pragma once
// A deliberately small HTTP/1.0 server for Prometheus scrapes: one thread, one connection at a
// time, `GET /metrics` only (404 elsewhere, 405 for other methods, 400 for garbage), requests
// capped at 8 KiB and 2 s per connection, `Connection: close`. Meant for a loopback address.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "core/status.h"

namespace affordance::server {

class MetricsHttpServer {
 public:
  using Render = std::function<std::string()>;

  // Binds `listen` (HOST:PORT, numeric or "localhost"; port 0 picks a free one) and serves.
  static core::StatusOr<std::unique_ptr<MetricsHttpServer>> Start(const std::string& listen,
                                                                  Render render);
  ~MetricsHttpServer();  // stops and joins
  MetricsHttpServer(const MetricsHttpServer&) = delete;
  MetricsHttpServer& operator=(const MetricsHttpServer&) = delete;

  int port() const { return port_; }

 private:
  MetricsHttpServer(int listen_fd, int wake_fd, int port, Render render);
  void Serve();
  void HandleConnection(int fd);

  const int listen_fd_, wake_fd_, port_;
  Render render_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace affordance::server
