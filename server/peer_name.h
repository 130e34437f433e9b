#pragma once
// The client address of a call, for logs and per-peer limits. Connections accepted by the
// daemon's ConnectionGate reach gRPC as file descriptors, so gRPC names their peer "fd:N"; the
// resolver the daemon installs (before serving) maps that back to "ipv4:HOST:PORT".
#include <grpcpp/server_context.h>

#include <functional>
#include <string>
#include <string_view>

namespace affordance::server {

using PeerResolver = std::function<std::string(std::string_view grpc_peer)>;

// Installs the resolver; call before the server handles calls (not synchronised with PeerOf).
void SetPeerResolver(PeerResolver resolver);
// context.peer(), resolved when a resolver is installed.
std::string PeerOf(const grpc::ServerContext& context);

}  // namespace affordance::server
