#include "server/connection_gate.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <grpcpp/server_posix.h>
#include <linux/tcp.h>
#include <netdb.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <vector>

namespace affordance::server {

struct ConnectionGate::Connection {
  std::string peer;  // gRPC's notation: ipv4:A.B.C.D:P, ipv6:[A::B]:P, unix:PATH
  ino_t inode = 0;   // the socket's identity: a reused descriptor number has another inode
  std::chrono::steady_clock::time_point accepted;
  bool shut_down = false;  // shut down by us; gRPC closes the descriptor soon after
};

namespace {

using Clock = std::chrono::steady_clock;

std::string PeerString(const sockaddr_storage& addr) {
  char host[INET6_ADDRSTRLEN] = {0};
  if (addr.ss_family == AF_INET) {
    const auto* in = reinterpret_cast<const sockaddr_in*>(&addr);
    inet_ntop(AF_INET, &in->sin_addr, host, sizeof(host));
    return std::string("ipv4:") + host + ":" + std::to_string(ntohs(in->sin_port));
  }
  if (addr.ss_family == AF_INET6) {
    const auto* in6 = reinterpret_cast<const sockaddr_in6*>(&addr);
    inet_ntop(AF_INET6, &in6->sin6_addr, host, sizeof(host));
    return std::string("ipv6:[") + host + "]:" + std::to_string(ntohs(in6->sin6_port));
  }
  return "unix:";
}

ino_t InodeOf(int fd) {
  struct stat st;
  return fstat(fd, &st) == 0 ? st.st_ino : 0;
}

bool TcpInfoOf(int fd, tcp_info* info) {
  socklen_t len = sizeof(*info);
  std::memset(info, 0, sizeof(*info));
  return getsockopt(fd, IPPROTO_TCP, TCP_INFO, info, &len) == 0;
}

int OpenReserve() { return open("/dev/null", O_RDONLY | O_CLOEXEC); }

core::StatusOr<int> ListenUnix(const std::string& path) {
  sockaddr_un addr{};
  if (path.empty() || path.size() >= sizeof(addr.sun_path)) {
    return core::InvalidArgument("unix socket path must have 1.." +
                                 std::to_string(sizeof(addr.sun_path) - 1) + " bytes");
  }
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return core::Unavailable(std::string("socket: ") + std::strerror(errno));
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.data(), path.size());
  struct stat st;
  if (lstat(path.c_str(), &st) == 0 && S_ISSOCK(st.st_mode)) unlink(path.c_str());
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 || listen(fd, 1024) != 0) {
    const std::string why = std::strerror(errno);
    close(fd);
    return core::Unavailable("cannot listen on unix:" + path + ": " + why);
  }
  return fd;
}

struct HostPort {
  std::string host, port;
};

core::StatusOr<HostPort> SplitHostPort(const std::string& address) {
  HostPort hp;
  if (!address.empty() && address[0] == '[') {
    const auto close_bracket = address.find(']');
    if (close_bracket == std::string::npos || close_bracket + 1 >= address.size() ||
        address[close_bracket + 1] != ':') {
      return core::InvalidArgument("malformed address '" + address + "' (want [V6]:PORT)");
    }
    hp.host = address.substr(1, close_bracket - 1);
    hp.port = address.substr(close_bracket + 2);
  } else {
    const auto colon = address.rfind(':');
    if (colon == std::string::npos) {
      return core::InvalidArgument("malformed address '" + address + "' (want HOST:PORT)");
    }
    hp.host = address.substr(0, colon);
    hp.port = address.substr(colon + 1);
  }
  if (hp.port.empty() || !std::all_of(hp.port.begin(), hp.port.end(), ::isdigit) ||
      std::stoul(hp.port) > 65535) {
    return core::InvalidArgument("malformed port in '" + address + "'");
  }
  return hp;
}

}  // namespace

int DescriptorLimit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return 1 << 20;
  return static_cast<int>(std::min<rlim_t>(limit.rlim_cur, 1 << 20));
}

int OpenDescriptors() {
  DIR* dir = opendir("/proc/self/fd");
  if (!dir) return 0;
  int count = 0;
  while (const dirent* entry = readdir(dir)) {
    if (entry->d_name[0] != '.') ++count;
  }
  closedir(dir);
  return count - 1;  // the directory stream's own descriptor
}

core::StatusOr<std::unique_ptr<ConnectionGate>> ConnectionGate::Listen(
    const std::string& address, ConnectionGateOptions options) {
  constexpr std::string_view kUnix = "unix:";
  if (address.rfind(kUnix, 0) == 0) {
    AFF_ASSIGN_OR_RETURN(const int fd, ListenUnix(address.substr(kUnix.size())));
    return std::unique_ptr<ConnectionGate>(
        new ConnectionGate(fd, 0, address, /*tcp=*/false, options));
  }
  AFF_ASSIGN_OR_RETURN(const HostPort hp, SplitHostPort(address));
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const char* host = hp.host.empty() ? nullptr : hp.host.c_str();
  if (const int rc = getaddrinfo(host, hp.port.c_str(), &hints, &found); rc != 0) {
    return core::InvalidArgument("cannot resolve '" + address + "': " + gai_strerror(rc));
  }
  std::string why = "no address";
  int fd = -1;
  for (addrinfo* ai = found; ai != nullptr && fd < 0; ai = ai->ai_next) {
    fd = socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, ai->ai_protocol);
    if (fd < 0) continue;
    const int on = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof(on));  // not SO_REUSEPORT: one daemon
    if (bind(fd, ai->ai_addr, ai->ai_addrlen) != 0 || listen(fd, 1024) != 0) {
      why = std::strerror(errno);
      close(fd);
      fd = -1;
    }
  }
  freeaddrinfo(found);
  if (fd < 0) return core::Unavailable("cannot listen on " + address + ": " + why);
  if (options.defer_accept.count() > 0) {
    const int seconds = static_cast<int>(options.defer_accept.count());
    setsockopt(fd, IPPROTO_TCP, TCP_DEFER_ACCEPT, &seconds, sizeof(seconds));
  }
  sockaddr_storage bound{};
  socklen_t len = sizeof(bound);
  getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len);
  const int port = bound.ss_family == AF_INET6
                       ? ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port)
                       : ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  std::string local_host = hp.host;
  if (local_host.empty() || local_host == "0.0.0.0") local_host = "127.0.0.1";
  if (local_host == "::") local_host = "::1";
  const bool v6 = local_host.find(':') != std::string::npos;
  const std::string local = (v6 ? "[" + local_host + "]" : local_host) + ":" + std::to_string(port);
  return std::unique_ptr<ConnectionGate>(
      new ConnectionGate(fd, port, local, /*tcp=*/true, options));
}

ConnectionGate::ConnectionGate(int listen_fd, int port, std::string local_address, bool tcp,
                               ConnectionGateOptions options)
    : listen_fd_(listen_fd),
      port_(port),
      local_address_(std::move(local_address)),
      tcp_(tcp),
      options_(options),
      reserve_fd_(OpenReserve()) {
  const int budget = DescriptorLimit() - OpenDescriptors() - options_.reserved_descriptors;
  stats_.max_connections = std::max(
      1, options_.max_connections > 0 ? std::min(options_.max_connections, budget) : budget);
}

ConnectionGate::~ConnectionGate() {
  Stop();
  if (reserve_fd_ >= 0) close(reserve_fd_);
}

void ConnectionGate::Start(grpc::Server* server) {
  server_ = server;
  last_loop_ns_ = Clock::now().time_since_epoch().count();
  thread_ = std::thread([this] { Run(); });
}

void ConnectionGate::Stop() {
  if (stop_.exchange(true)) return;
  if (thread_.joinable()) thread_.join();
  close(listen_fd_);
}

ConnectionGateStats ConnectionGate::stats() const {
  std::lock_guard lock(mutex_);
  ConnectionGateStats s = stats_;
  s.open = static_cast<int>(connections_.size());
  return s;
}

Clock::time_point ConnectionGate::last_loop() const {
  return Clock::time_point(Clock::duration(last_loop_ns_.load()));
}

std::string ConnectionGate::ResolvePeer(std::string_view grpc_peer) const {
  constexpr std::string_view kFd = "fd:";
  if (grpc_peer.substr(0, kFd.size()) != kFd) return std::string(grpc_peer);
  int fd = -1;
  try {
    fd = std::stoi(std::string(grpc_peer.substr(kFd.size())));
  } catch (const std::exception&) {
    return std::string(grpc_peer);
  }
  std::lock_guard lock(mutex_);
  const auto it = connections_.find(fd);
  return it == connections_.end() ? std::string(grpc_peer) : it->second->peer;
}

void ConnectionGate::Run() {
  auto next_sweep = Clock::now();
  std::vector<pollfd> fds;
  while (!stop_) {
    fds.assign(1, pollfd{listen_fd_, POLLIN, 0});
    for (const Pending& p : pending_) fds.push_back(pollfd{p.fd, POLLIN, 0});
    const int ready = poll(fds.data(), fds.size(), 100);
    last_loop_ns_ = Clock::now().time_since_epoch().count();
    if (stop_) break;
    if (ready > 0) {
      // Pending connections that spoke (or hung up) leave the pending stage, newest last.
      std::deque<Pending> waiting;
      for (std::size_t i = 0; i < pending_.size(); ++i) {
        if (fds[i + 1].revents != 0) {
          HandOver(pending_[i]);
        } else {
          waiting.push_back(std::move(pending_[i]));
        }
      }
      pending_ = std::move(waiting);
      if (fds[0].revents & POLLIN) AcceptPending();
      std::lock_guard lock(mutex_);
      stats_.pending = static_cast<int>(pending_.size());
    }
    // A connection that has sent nothing within silent_timeout is closed unheard.
    const auto now = Clock::now();
    while (!pending_.empty() && now - pending_.front().accepted > options_.silent_timeout) {
      {
        std::lock_guard lock(mutex_);  // counted before the peer can see the close
        ++stats_.expired;
      }
      close(pending_.front().fd);
      pending_.pop_front();
    }
    if (now >= next_sweep) {
      Sweep();
      next_sweep = now + std::chrono::milliseconds(250);
    }
  }
  for (const Pending& p : pending_) close(p.fd);
  pending_.clear();
}

void ConnectionGate::Shed(int fd) {
  close(fd);
  ++stats_.shed;
}

void ConnectionGate::HandOver(const Pending& pending) {
  if (tcp_) {
    const int on = 1;
    setsockopt(pending.fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof(on));
  }
  {
    std::lock_guard lock(mutex_);
    auto connection = std::make_unique<Connection>();
    connection->peer = pending.peer;
    connection->inode = InodeOf(pending.fd);
    connection->accepted = pending.accepted;
    order_.push_back({pending.fd, connection->inode});
    connections_[pending.fd] = std::move(connection);
    ++stats_.accepted;
  }
  grpc::AddInsecureChannelFromFd(server_, pending.fd);
}

void ConnectionGate::AcceptPending() {
  for (int accepted = 0; accepted < 64 && !stop_; ++accepted) {
    sockaddr_storage addr{};
    socklen_t len = sizeof(addr);
    const int fd =
        accept4(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len, SOCK_CLOEXEC | SOCK_NONBLOCK);
    const int error = errno;
    if (fd < 0) {
      if (error == EINTR || error == ECONNABORTED) continue;
      if (error == EAGAIN || error == EWOULDBLOCK) return;
      // EMFILE/ENFILE (or another transient failure): take the pending connection off the queue
      // with the reserved descriptor, so the listener does not spin on it, and back off.
      {
        std::lock_guard lock(mutex_);
        ++stats_.accept_errors;
        if (reserve_fd_ >= 0) {
          close(reserve_fd_);
          const int queued = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
          if (queued >= 0) Shed(queued);
          reserve_fd_ = OpenReserve();
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      return;
    }
    std::lock_guard lock(mutex_);
    int live = static_cast<int>(pending_.size());
    for (const auto& [_, c] : connections_) live += c->shut_down ? 0 : 1;
    const bool over = static_cast<int>(connections_.size() + pending_.size()) >=
                      stats_.max_connections + options_.reserved_descriptors / 2;
    if (!over && live >= stats_.max_connections) {
      // Room is made by the connection that has waited longest without a word, else by the
      // idlest handed-over one; a newcomer finding every slot busy is turned away.
      if (!pending_.empty()) {
        Shed(pending_.front().fd);
        pending_.pop_front();
      } else if (!EvictIdlest()) {
        Shed(fd);
        continue;
      }
    } else if (over) {
      Shed(fd);
      continue;
    }
    pending_.push_back(Pending{fd, tcp_ ? PeerString(addr) : local_address_, Clock::now()});
  }
}

bool ConnectionGate::EvictIdlest() {
  if (!tcp_) return false;
  // First choice: the oldest handed-over connection that has not sent a byte (possible when it
  // hung up before speaking), found from the front of the accept order within a bounded look.
  int looked = 0;
  for (auto it = order_.begin(); it != order_.end() && looked < 64;) {
    const auto found = connections_.find(it->fd);
    if (found == connections_.end() || found->second->inode != it->inode ||
        found->second->shut_down || InodeOf(it->fd) != it->inode) {
      it = order_.erase(it);  // closed by gRPC, or already shut down
      continue;
    }
    ++looked;
    tcp_info info;
    if (TcpInfoOf(it->fd, &info) && info.tcpi_bytes_received == 0) {
      ShutDown(it->fd, found->second.get());
      order_.erase(it);
      return true;
    }
    ++it;
  }
  // Otherwise the connection silent longest, if it has been silent long enough.
  int idlest = -1;
  std::uint32_t idlest_ms = 0;
  for (const auto& [fd, c] : connections_) {
    tcp_info info;
    // The inode check: a number gRPC closed may already name another descriptor.
    if (c->shut_down || InodeOf(fd) != c->inode || !TcpInfoOf(fd, &info)) continue;
    if (idlest < 0 || info.tcpi_last_data_recv > idlest_ms) {
      idlest = fd;
      idlest_ms = info.tcpi_last_data_recv;
    }
  }
  if (idlest < 0 || idlest_ms < options_.min_idle_to_evict.count()) return false;
  ShutDown(idlest, connections_[idlest].get());
  return true;
}

void ConnectionGate::ShutDown(int fd, Connection* connection) {
  shutdown(fd, SHUT_RDWR);  // gRPC sees the end of the stream and closes the descriptor
  connection->shut_down = true;
  ++stats_.evicted;
}

void ConnectionGate::Sweep() {
  std::lock_guard lock(mutex_);
  for (auto it = connections_.begin(); it != connections_.end();) {
    const int fd = it->first;
    Connection& c = *it->second;
    if (InodeOf(fd) != c.inode) {  // closed by gRPC (the number may be reused by now)
      it = connections_.erase(it);
      continue;
    }
    ++it;
  }
  // Entries whose connection is gone or shut down leave the accept order.
  order_.erase(std::remove_if(order_.begin(), order_.end(),
                              [this](const Accepted& a) {
                                const auto found = connections_.find(a.fd);
                                return found == connections_.end() ||
                                       found->second->inode != a.inode || found->second->shut_down;
                              }),
               order_.end());
}

}  // namespace affordance::server
