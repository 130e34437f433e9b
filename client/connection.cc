#include "client/connection.h"

#include <chrono>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "client/credentials.h"

namespace affordance::client {

int ExitCodeFor(core::StatusCode code) {
  using C = core::StatusCode;
  switch (code) {
    case C::kOk:
      return kExitOk;
    case C::kInvalidArgument:
      return kExitBadInput;
    case C::kUnavailable:
      return kExitUnavailable;
    case C::kNotFound:
      return kExitNotFound;
    case C::kDeadlineExceeded:
      return kExitDeadline;
    case C::kUnauthenticated:
    case C::kPermissionDenied:
      return kExitDenied;
    default:
      return kExitOther;
  }
}

// Retries with exponential backoff, honouring the daemon's pushback: RESOURCE_EXHAUSTED (the
// daemon's overload answer, given before any work) for every method, and UNAVAILABLE (not yet
// connected, restarting) for the methods that change nothing, since a Teach or Forget cut off
// mid-call may have been applied. The daemon sends a negative pushback for a refusal that a
// retry cannot cure (a cloud over the limits), which stops the retries.
constexpr char kRetryServiceConfig[] = R"json({"methodConfig": [
  {"name": [{"service": "affordance.v1.Affordance", "method": "Teach"},
            {"service": "affordance.v1.Affordance", "method": "Forget"},
            {"service": "affordance.v1.Affordance", "method": "Backup"},
            {"service": "affordance.v1.Affordance", "method": "Capture"}],
   "retryPolicy": {"maxAttempts": 5, "initialBackoff": "0.1s", "maxBackoff": "2s",
                   "backoffMultiplier": 2, "retryableStatusCodes": ["RESOURCE_EXHAUSTED"]}},
  {"name": [{"service": "affordance.v1.Affordance"}, {"service": "grpc.health.v1.Health"}],
   "retryPolicy": {"maxAttempts": 5, "initialBackoff": "0.1s", "maxBackoff": "2s",
                   "backoffMultiplier": 2,
                   "retryableStatusCodes": ["RESOURCE_EXHAUSTED", "UNAVAILABLE"]}}]})json";

std::shared_ptr<grpc::Channel> MakeChannel(const GlobalOptions& options) {
  grpc::ChannelArguments args;
  args.SetServiceConfigJSON(kRetryServiceConfig);
  args.SetInt(GRPC_ARG_PER_RPC_RETRY_BUFFER_SIZE, 16 << 20);  // uploads up to 16 MiB are retried
  args.SetMaxReceiveMessageSize(-1);  // GetInstance with a stored cloud may exceed 4 MiB
  args.SetMaxSendMessageSize(-1);     // the daemon enforces its own upload limit
  client::CredentialOptions credentials;
  credentials.token_file = options.token_file;
  credentials.tls_ca_file = options.tls_ca;
  credentials.tls_cert_file = options.tls_cert;
  credentials.tls_key_file = options.tls_key;
  std::string error;
  auto channel = client::CreateChannel(options.server, credentials, args, &error);
  if (!channel) std::exit(ReportError(core::InvalidArgument(error)));
  return channel;
}

std::unique_ptr<v1::Affordance::Stub> MakeStub(const GlobalOptions& options) {
  return v1::Affordance::NewStub(MakeChannel(options));
}

std::unique_ptr<grpc::ClientContext> MakeContext(const GlobalOptions& options) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(options.timeout_s * 1000)));
  return context;
}

namespace {
bool json_errors = false;

void PrintError(const std::string& code, const std::string& message, bool json_document) {
  std::cerr << "affordance: " << code << ": " << message << "\n";
  if (json_errors && json_document) {
    std::cout << nlohmann::json{{"error", {{"code", code}, {"message", message}}}}.dump() << "\n";
  }
}
}  // namespace

void SetJsonErrors(bool json) { json_errors = json; }

int ReportError(const core::Status& status, bool json_document) {
  PrintError(core::StatusCodeName(status.code()), status.message(), json_document);
  return ExitCodeFor(status.code());
}

int ReportUsage(const std::string& message) {
  PrintError("USAGE", message + " (see --help)", true);
  return kExitUsage;
}

core::Status ReadFileBytes(const std::string& path, std::string* bytes) {
  if (path == "-") {
    std::ostringstream data;
    data << std::cin.rdbuf();
    *bytes = std::move(data).str();
    if (std::cin.bad()) return core::NotFound("cannot read stdin");
    return core::Status::Ok();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::NotFound("cannot read " + path);
  std::ostringstream data;
  data << in.rdbuf();
  *bytes = std::move(data).str();
  return core::Status::Ok();
}

core::Status AsBadInput(const core::Status& status) {
  if (status.ok() || status.code() == core::StatusCode::kNotFound) return status;
  return core::InvalidArgument(status.message());
}

}  // namespace affordance::client
