#pragma once
// What every subcommand shares: the global options, a channel/stub to the daemon, deadlines,
// exit codes and error reporting.
#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "affordance/v1/affordance.grpc.pb.h"

namespace affordance::client {

// Exit codes of the `affordance` CLI.
enum ExitCode : int {
  kExitOk = 0,
  kExitOther = 1,
  kExitUsage = 2,
  kExitBadInput = 3,     // INVALID_ARGUMENT
  kExitUnavailable = 4,  // the daemon cannot be reached or is not ready
  kExitNotFound = 5,     // NOT_FOUND (also an unreadable local file)
};

struct GlobalOptions {
  std::string server = "127.0.0.1:50051";
  double timeout_s = 60;
  bool json = false;
  std::string token_file;         // bearer token file (never the token itself on the command line)
  std::string tls_ca;             // PEM CA of the daemon's certificate: TLS when set
  std::string tls_cert, tls_key;  // client certificate and key (mTLS)
};

int ExitCodeFor(grpc::StatusCode code);
const char* CodeName(grpc::StatusCode code);

std::shared_ptr<grpc::Channel> MakeChannel(const GlobalOptions& options);
std::unique_ptr<v1::Affordance::Stub> MakeStub(const GlobalOptions& options);
// A context whose deadline is now + timeout_s.
std::unique_ptr<grpc::ClientContext> MakeContext(const GlobalOptions& options);

// Prints "affordance: CODE: message" to stderr and returns the exit code for it.
int ReportError(const grpc::Status& status);

// Reads a whole file. NOT_FOUND (as a grpc::Status, for uniform reporting) when unreadable.
grpc::Status ReadFileBytes(const std::string& path, std::string* bytes);

}  // namespace affordance::client
