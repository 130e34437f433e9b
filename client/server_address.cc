#include "client/server_address.h"

#include <algorithm>

namespace affordance::client {

std::string WithDefaultPort(const std::string& address) {
  const std::string port = std::to_string(kDefaultPort);
  if (address.empty()) return "127.0.0.1:" + port;
  for (const char* scheme : {"unix:", "unix-abstract:", "dns:", "ipv4:", "ipv6:", "vsock:"}) {
    if (address.rfind(scheme, 0) == 0) return address;
  }
  if (address.front() == '[') {
    const auto close = address.find(']');
    if (close == std::string::npos) return address;  // malformed: let gRPC say so
    if (close + 1 == address.size()) return address + ":" + port;
    if (address.compare(close + 1, std::string::npos, ":") == 0) return address + port;
    return address;
  }
  const auto colons = std::count(address.begin(), address.end(), ':');
  if (colons == 0) return address + ":" + port;
  if (colons > 1) return "[" + address + "]:" + port;  // a bare IPv6 address
  if (address.back() == ':') return address + port;
  return address;
}

}  // namespace affordance::client
