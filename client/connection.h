#pragma once
// What every subcommand shares: the global options, a channel/stub to the daemon, deadlines,
// exit codes and error reporting.
#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "affordance/v1/affordance.grpc.pb.h"
#include "client/grpc_status.h"
#include "core/status.h"

namespace affordance::client {

// Exit codes of the `affordance` CLI (explained in client/help_text.cc's table).
enum ExitCode : int {
  kExitOk = 0,
  kExitOther = 1,
  kExitUsage = 2,
  kExitBadInput = 3,     // INVALID_ARGUMENT (also a local file the client cannot use)
  kExitUnavailable = 4,  // the daemon cannot be reached or is not ready
  kExitNotFound = 5,     // NOT_FOUND (also an unreadable local file)
  kExitDeadline = 6,     // DEADLINE_EXCEEDED
  kExitDenied = 7,       // UNAUTHENTICATED, PERMISSION_DENIED
};

struct GlobalOptions {
  std::string server = "127.0.0.1:50051";
  double timeout_s = 60;
  bool json = false;
  std::string token_file;         // bearer token file (never the token itself on the command line)
  std::string tls_ca;             // PEM CA of the daemon's certificate: TLS when set
  std::string tls_cert, tls_key;  // client certificate and key (mTLS)
};

int ExitCodeFor(core::StatusCode code);

std::shared_ptr<grpc::Channel> MakeChannel(const GlobalOptions& options);
std::unique_ptr<v1::Affordance::Stub> MakeStub(const GlobalOptions& options);
// A context whose deadline is now + timeout_s.
std::unique_ptr<grpc::ClientContext> MakeContext(const GlobalOptions& options);

// With --json, errors are also printed to stdout as {"error":{"code":C,"message":M}}.
void SetJsonErrors(bool json);
// Prints "affordance: CODE: message" to stderr (CODE: core::StatusCodeName), and the JSON error
// document with --json unless `json_document` is false (for a command that reports the error
// inside its own document); returns the exit code for it.
int ReportError(const core::Status& status, bool json_document = true);
// A daemon's answer, through FromGrpc (client/grpc_status.h).
inline int ReportError(const grpc::Status& status, bool json_document = true) {
  return ReportError(FromGrpc(status), json_document);
}
// A usage error found after parsing ("classify: no input"): like ReportError with code USAGE,
// returns kExitUsage.
int ReportUsage(const std::string& message);

// Reads a whole file, or standard input for "-"; NotFound when unreadable.
core::Status ReadFileBytes(const std::string& path, std::string* bytes);
// A local input file the client could not use (a manifest, a mesh): NotFound stays NotFound,
// any other error is the user's bad input, InvalidArgument (exit code 3).
core::Status AsBadInput(const core::Status& status);

}  // namespace affordance::client
