#include "server/auth.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "core/util/printable.h"
#include "server/peer_name.h"

namespace affordance::server {
namespace {

const grpc::Status kUnauthenticated(grpc::StatusCode::UNAUTHENTICATED, "authentication required");
const grpc::Status kDenied(grpc::StatusCode::PERMISSION_DENIED, "permission denied");
const grpc::Status kPeerBusy(grpc::StatusCode::RESOURCE_EXHAUSTED,
                             "too many requests in flight from this client; retry later");

std::string_view ShortName(std::string_view method) {
  const auto slash = method.rfind('/');
  return slash == std::string_view::npos ? method : method.substr(slash + 1);
}

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

core::StatusOr<std::string> ReadToken(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::NotFound("cannot read token file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  std::string token = text.str();
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r' || token.back() == ' ' ||
                            token.back() == '\t')) {
    token.pop_back();
  }
  if (token.empty()) return core::InvalidArgument("token file " + path + " is empty");
  for (char c : token) {
    // Metadata values must be printable ASCII; a token with anything else can never match.
    if (c < 0x21 || c > 0x7e) {
      return core::InvalidArgument("token file " + path + " has non-printable characters");
    }
  }
  return token;
}

// A configured file wins; else the systemd credential when it exists; else none.
core::Status LoadOne(const std::string& configured, const char* credentials_dir,
                     const char* credential, std::optional<std::string>* out) {
  std::string path = configured;
  if (path.empty() && credentials_dir && *credentials_dir) {
    const std::string candidate = std::string(credentials_dir) + "/" + credential;
    struct stat st;
    if (stat(candidate.c_str(), &st) == 0) path = candidate;
  }
  if (path.empty()) return core::Status::Ok();
  AFF_ASSIGN_OR_RETURN(*out, ReadToken(path));
  return core::Status::Ok();
}

}  // namespace

core::StatusOr<unsigned> ParseRights(const std::vector<std::string>& names) {
  unsigned rights = 0;
  for (const std::string& name : names) {
    if (name == "read") {
      rights |= RightOf(Access::kRead);
    } else if (name == "write") {
      rights |= RightOf(Access::kWrite);
    } else if (name == "capture") {
      rights |= RightOf(Access::kCapture);
    } else {
      return core::InvalidArgument("unknown right '" + core::Printable(name, 32) +
                                   "' (expected read, write or capture)");
    }
  }
  return rights;
}

Access RequiredAccess(std::string_view method) {
  const std::string_view name = ShortName(method);
  if (name == "Capture") return Access::kCapture;
  if (StartsWith(name, "Classify") || StartsWith(name, "List") || StartsWith(name, "Get")) {
    return Access::kRead;
  }
  return Access::kWrite;
}

bool ConstantTimeEquals(std::string_view a, std::string_view b) {
  // Walks the whole of `b` (the presented value) whatever the contents; differences accumulate.
  volatile unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    diff = diff | static_cast<unsigned char>(x ^ static_cast<unsigned char>(b[i]));
  }
  return diff == 0;
}

core::StatusOr<Tokens> LoadTokens(const SecurityConfig& security, const char* credentials_dir) {
  Tokens tokens;
  AFF_ASSIGN_OR_RETURN(tokens.read_rights, ParseRights(security.read_token_rights));
  AFF_ASSIGN_OR_RETURN(tokens.write_rights, ParseRights(security.write_token_rights));
  AFF_RETURN_IF_ERROR(
      LoadOne(security.write_token_file, credentials_dir, "write_token", &tokens.write));
  AFF_RETURN_IF_ERROR(
      LoadOne(security.read_token_file, credentials_dir, "read_token", &tokens.read));
  return tokens;
}

std::string PeerHost(std::string_view peer) {
  if (!StartsWith(peer, "ipv4:") && !StartsWith(peer, "ipv6:")) return std::string(peer);
  const auto colon = peer.rfind(':');
  return std::string(colon > 4 ? peer.substr(0, colon) : peer);
}

CallPermit::CallPermit(CallPermit&& other) noexcept
    : status_(std::move(other.status_)), release_(std::move(other.release_)) {
  other.release_ = nullptr;
}

CallPermit::~CallPermit() {
  if (release_) release_();
}

CallGuard::CallGuard(Tokens tokens, int max_concurrent_per_peer)
    : tokens_(std::move(tokens)), max_per_peer_(max_concurrent_per_peer) {}

void CallGuard::ReplaceTokens(Tokens tokens) {
  std::unique_lock lock(tokens_mutex_);
  tokens_ = std::move(tokens);
}

grpc::Status CallGuard::Authorize(Access access,
                                  std::optional<std::string_view> authorization) const {
  std::shared_lock lock(tokens_mutex_);
  const unsigned right = RightOf(access);
  const std::string* accepted[2] = {nullptr, nullptr};
  if (access == Access::kRead) {
    if (!tokens_.read) return grpc::Status::OK;  // no read token: reads are open
    if (tokens_.read_rights & right) accepted[0] = &*tokens_.read;
    if (tokens_.write && (tokens_.write_rights & right)) accepted[1] = &*tokens_.write;
  } else if (tokens_.write) {
    if (tokens_.write_rights & right) accepted[0] = &*tokens_.write;
    if (tokens_.read && (tokens_.read_rights & right)) accepted[1] = &*tokens_.read;
  } else if (tokens_.read) {
    accepted[0] = &*tokens_.read;  // never more open than reads
  } else {
    return grpc::Status::OK;  // no token at all: open
  }
  // The scheme is case-insensitive (RFC 7235 section 2.1); the token itself is not.
  constexpr std::string_view kBearer = "bearer ";
  if (!authorization || authorization->size() <= kBearer.size() ||
      !std::equal(kBearer.begin(), kBearer.end(), authorization->begin(), [](char a, char b) {
        return a == std::tolower(static_cast<unsigned char>(b));
      })) {
    return kUnauthenticated;
  }
  const std::string_view presented = authorization->substr(kBearer.size());
  bool match = false;
  for (const std::string* token : accepted) {
    if (token) match = ConstantTimeEquals(*token, presented) || match;  // no short cut
  }
  return match ? grpc::Status::OK : kDenied;
}

CallPermit CallGuard::Enter(const grpc::ServerContext* context, std::string_view method,
                            Access access) {
  std::optional<std::string_view> authorization;
  const auto& metadata = context->client_metadata();
  const auto found = metadata.find("authorization");
  if (found != metadata.end()) {
    authorization = std::string_view(found->second.data(), found->second.size());
  }
  grpc::Status status = Authorize(access, authorization);
  if (!status.ok()) return CallPermit(std::move(status));
  if (max_per_peer_ <= 0 || ShortName(method) == "GetStatus") return CallPermit();

  std::string host = PeerHost(PeerOf(*context));
  std::lock_guard lock(peers_mutex_);
  int& count = peers_[host];
  if (count >= max_per_peer_) {
    if (count == 0) peers_.erase(host);
    return CallPermit(kPeerBusy);
  }
  ++count;
  return CallPermit([this, host = std::move(host)] {
    std::lock_guard release_lock(peers_mutex_);
    const auto it = peers_.find(host);
    if (it != peers_.end() && --it->second <= 0) peers_.erase(it);
  });
}

int CallGuard::in_flight(const std::string& host) const {
  std::lock_guard lock(peers_mutex_);
  const auto it = peers_.find(host);
  return it == peers_.end() ? 0 : it->second;
}

}  // namespace affordance::server
