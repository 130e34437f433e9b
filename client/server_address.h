#pragma once
// The daemon address the CLI dials: --server, else $AFFORDANCE_SERVER, else 127.0.0.1:50051.
// A host without a port gets the default port (affordanced's `listen` default).
#include <string>

namespace affordance::client {

inline constexpr int kDefaultPort = 50051;

// "host" -> "host:50051", "host:" -> "host:50051", "::1" or "[::1]" -> "[::1]:50051";
// "host:port", "[v6]:port" and gRPC URIs with a scheme ("unix:/run/a.sock", "dns:///h:1")
// are returned unchanged.
std::string WithDefaultPort(const std::string& address);

}  // namespace affordance::client
