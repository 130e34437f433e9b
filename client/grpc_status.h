#pragma once
// The CLI's one mapping from the daemon's gRPC answers to core::Status: every error the client
// reports is a core::Status (its local ones too: a file it cannot read, a bad option), named by
// core::StatusCodeName.
#include <grpcpp/grpcpp.h>

#include "core/status.h"

namespace affordance::client {

// gRPC's canonical codes onto the core's (the same names: CANCELLED to kCancelled, ...; a code
// outside gRPC's 17 to kUnknown).
core::StatusCode FromGrpcCode(grpc::StatusCode code);
// The code mapped, the message kept.
core::Status FromGrpc(const grpc::Status& status);

}  // namespace affordance::client
