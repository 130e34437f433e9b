#include "server/peer_name.h"

namespace affordance::server {
namespace {

PeerResolver& Resolver() {
  static PeerResolver resolver;
  return resolver;
}

}  // namespace

void SetPeerResolver(PeerResolver resolver) { Resolver() = std::move(resolver); }

std::string PeerOf(const grpc::ServerContext& context) {
  const std::string peer = context.peer();
  const PeerResolver& resolver = Resolver();
  return resolver ? resolver(peer) : peer;
}

}  // namespace affordance::server
