#pragma once
// The daemon's transport: TLS from PEM files (optionally requiring client certificates signed by
// a CA: mutual TLS), or plaintext when no certificate is configured.
#include <grpcpp/security/server_credentials.h>

#include <memory>

#include "config/daemon_config.h"
#include "core/status.h"

namespace affordance::server {

core::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const SecurityConfig& security);

}  // namespace affordance::server
