#pragma once
// Per-call authorization and per-peer limits for affordanced.
//
// Tokens: `authorization: Bearer <token>` metadata, compared in constant time. Access levels:
// Classify*, List*, Get* need read (the read or the write token); everything else of the
// affordance service (Teach, Forget, Backup, Capture, ...) needs write; health and reflection are
// other services and never reach these handlers. A level with no token configured is open, except
// that writes are never more open than reads (with only a read token, writes need it as well).
// Missing or malformed credentials -> UNAUTHENTICATED; a wrong or insufficient token ->
// PERMISSION_DENIED; messages carry no detail.
//
// gRPC's AuthMetadataProcessor aborts on insecure credentials and a server interceptor cannot
// refuse a call, so the handlers ask the guard first (EnterCall), in their common path.
#include <grpcpp/server_context.h>

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "config/daemon_config.h"
#include "core/status.h"

namespace affordance::server {

// What a call touches: the knowledge base read, the knowledge base changed, or the camera.
enum class Access { kRead, kWrite, kCapture };

// The rights a token grants (security.read_token_rights / write_token_rights), a bit per Access.
constexpr unsigned RightOf(Access access) { return 1u << static_cast<unsigned>(access); }
constexpr unsigned kDefaultReadRights = RightOf(Access::kRead);
constexpr unsigned kDefaultWriteRights =
    RightOf(Access::kRead) | RightOf(Access::kWrite) | RightOf(Access::kCapture);
// "read" | "write" | "capture" names -> bits; InvalidArgument for another name.
core::StatusOr<unsigned> ParseRights(const std::vector<std::string>& names);

// The access a method of affordance.v1.Affordance needs by its name alone ("Teach" or
// "/affordance.v1.Affordance/Teach"): uploads are read, Capture is capture. Unknown names need
// write: a new method is closed until classified. Handlers raise it by what the request
// touches (a Classify from the Kinect needs capture).
Access RequiredAccess(std::string_view method);

// Equality whose running time depends only on the lengths, not on where the inputs differ.
bool ConstantTimeEquals(std::string_view a, std::string_view b);

struct Tokens {
  std::optional<std::string> read;
  std::optional<std::string> write;
  unsigned read_rights = kDefaultReadRights;
  unsigned write_rights = kDefaultWriteRights;
};

// Reads the token files of `security`, falling back to `credentials_dir`/{write_token,read_token}
// (systemd LoadCredential) for a key left empty; `credentials_dir` may be null. A named file that
// is missing, unreadable or empty is an error; trailing whitespace is trimmed.
core::StatusOr<Tokens> LoadTokens(const SecurityConfig& security, const char* credentials_dir);

// "ipv4:127.0.0.1:5555" -> "ipv4:127.0.0.1" (a client host, whatever its connection).
std::string PeerHost(std::string_view peer);

// The outcome of CallGuard::Enter; holds the caller's per-peer slot until destroyed.
class CallPermit {
 public:
  CallPermit() = default;  // allowed, nothing held
  explicit CallPermit(grpc::Status refused) : status_(std::move(refused)) {}
  explicit CallPermit(std::function<void()> release) : release_(std::move(release)) {}
  CallPermit(CallPermit&& other) noexcept;
  CallPermit(const CallPermit&) = delete;
  CallPermit& operator=(const CallPermit&) = delete;
  CallPermit& operator=(CallPermit&&) = delete;
  ~CallPermit();

  bool ok() const { return status_.ok(); }
  const grpc::Status& status() const { return status_; }

 private:
  grpc::Status status_;
  std::function<void()> release_;
};

class CallGuard {
 public:
  CallGuard(Tokens tokens, int max_concurrent_per_peer);

  // Authorization only (no slot): OK, UNAUTHENTICATED or PERMISSION_DENIED. `authorization` is
  // the metadata value, absent when the client sent none.
  // Reads are open without a read token; other access is open only without any token, and
  // needs the read token when only that one is configured (never more open than reads). A token
  // is accepted when its rights include the access; the "Bearer" scheme is case-insensitive.
  grpc::Status Authorize(Access access, std::optional<std::string_view> authorization) const;
  grpc::Status Authorize(std::string_view method,
                         std::optional<std::string_view> authorization) const {
    return Authorize(RequiredAccess(method), authorization);
  }
  // Authorizes and takes a per-peer slot (not for GetStatus, which monitoring calls under load).
  CallPermit Enter(const grpc::ServerContext* context, std::string_view method, Access access);
  CallPermit Enter(const grpc::ServerContext* context, std::string_view method) {
    return Enter(context, method, RequiredAccess(method));
  }
  // SIGHUP: new tokens for the calls that start from now on.
  void ReplaceTokens(Tokens tokens);
  int in_flight(const std::string& host) const;

 private:
  mutable std::shared_mutex tokens_mutex_;
  Tokens tokens_;
  const int max_per_peer_;
  mutable std::mutex peers_mutex_;
  std::unordered_map<std::string, int> peers_;  // host -> admitted calls in flight
};

// The handlers' first step: `guard` may be null (no authorization, no per-peer limit).
inline CallPermit EnterCall(CallGuard* guard, const grpc::ServerContext* context,
                            std::string_view method) {
  return guard ? guard->Enter(context, method) : CallPermit();
}
inline CallPermit EnterCall(CallGuard* guard, const grpc::ServerContext* context,
                            std::string_view method, Access access) {
  return guard ? guard->Enter(context, method, access) : CallPermit();
}

}  // namespace affordance::server
