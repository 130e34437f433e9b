#pragma once
// The daemon's own listener for plaintext addresses: it accepts connections itself and hands each
// one to the gRPC server (grpc::AddInsecureChannelFromFd), so that running out of descriptors
// never reaches gRPC 1.51's accept loop, which stops listening for good after one EMFILE.
//
// Contract:
// - At most `max_connections` connections are open at once (by default the descriptor limit less
//   a reserve for the store, the camera and the metrics endpoint). At the cap the oldest
//   connection that has never sent a byte is shut down to make room, else the one silent longest
//   (TCP_INFO last_data_recv, at least `min_idle_to_evict`); when every connection is busy the
//   newcomer is closed at once (shed).
// - A connection that has sent no byte within `silent_timeout` is shut down (an idle flood cannot
//   hold descriptors for gRPC's two-minute handshake timeout).
// - accept4 failing with EMFILE/ENFILE (another part of the process used the descriptors) frees a
//   reserved descriptor, accepts and closes the pending connection, and backs off; the listener
//   keeps listening.
// - The peers gRPC reports for such connections ("fd:N") are resolved to the address accepted.
// Thread-safe; one accept thread, stopped by Stop() or the destructor.
#include <grpcpp/server.h>
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>

#include "core/status.h"

namespace affordance::server {

struct ConnectionGateOptions {
  int max_connections = 0;                             // 0: descriptor limit less the reserve
  int reserved_descriptors = 64;                       // kept free beside the connections
  std::chrono::milliseconds silent_timeout{10'000};    // no byte received by then: shut down
  std::chrono::milliseconds min_idle_to_evict{1'000};  // at the cap, evict only this idle
};

struct ConnectionGateStats {
  int open = 0;                     // connections handed to gRPC and still open
  int max_connections = 0;          // the effective cap
  std::uint64_t accepted = 0;       // handed to gRPC
  std::uint64_t shed = 0;           // closed at once (cap reached, every connection busy)
  std::uint64_t evicted = 0;        // idle connections shut down at the cap or when silent
  std::uint64_t accept_errors = 0;  // accept4 failures (EMFILE, ENFILE, ...), recovered
};

class ConnectionGate {
 public:
  // Binds and listens on "HOST:PORT", "[V6]:PORT" or "unix:PATH" (port 0 picks one).
  // InvalidArgument for a malformed address, Unavailable when it cannot bind.
  static core::StatusOr<std::unique_ptr<ConnectionGate>> Listen(const std::string& address,
                                                                ConnectionGateOptions options);
  ~ConnectionGate();
  ConnectionGate(const ConnectionGate&) = delete;
  ConnectionGate& operator=(const ConnectionGate&) = delete;

  // Starts the accept thread; connections go to `server` (not owned, outlives Stop()).
  void Start(grpc::Server* server);
  // Stops accepting and closes the listening socket; handed connections stay with gRPC.
  void Stop();

  int port() const { return port_; }  // 0 for unix sockets
  // An address a local client reaches this listener by ("127.0.0.1:PORT" for a wildcard bind).
  const std::string& local_address() const { return local_address_; }
  ConnectionGateStats stats() const;
  // When the accept loop last ran (it wakes at least every 100 ms while healthy).
  std::chrono::steady_clock::time_point last_loop() const;
  // gRPC's peer string for a handed connection ("fd:7") -> the accepted peer
  // ("ipv4:127.0.0.1:40512"); any other string is returned as it is.
  std::string ResolvePeer(std::string_view grpc_peer) const;

 private:
  struct Connection;
  ConnectionGate(int listen_fd, int port, std::string local_address, bool tcp,
                 ConnectionGateOptions options);
  void Run();
  void AcceptPending();
  void Sweep();
  bool EvictIdlest();
  void ShutDown(int fd, Connection* connection);
  void Shed(int fd);

  const int listen_fd_;
  const int port_;
  const std::string local_address_;
  const bool tcp_;
  ConnectionGateOptions options_;
  int reserve_fd_ = -1;
  grpc::Server* server_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> last_loop_ns_{0};

  mutable std::mutex mutex_;
  struct Accepted {
    int fd;
    ino_t inode;
  };
  std::unordered_map<int, std::unique_ptr<Connection>> connections_;  // by fd; guarded
  std::deque<Accepted> order_;  // accept order, oldest first; guarded
  ConnectionGateStats stats_;   // guarded
};

// The descriptors this process may open (RLIMIT_NOFILE soft limit) and those open now.
int DescriptorLimit();
int OpenDescriptors();

}  // namespace affordance::server
