#pragma once
// How the `affordance` CLI (and tests) reach a secured affordanced: TLS from a CA file (plus an
// optional client certificate for mutual TLS) and a bearer token read from a file, sent as
// `authorization: Bearer <token>` on every call by a client interceptor (so it also works over
// plaintext loopback, where gRPC refuses call credentials).
#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

namespace affordance::client {

struct CredentialOptions {
  std::string token_file;       // empty: no token
  std::string tls_ca_file;      // empty: plaintext; else PEM roots that signed the server cert
  std::string tls_cert_file;    // optional client certificate (mTLS), PEM
  std::string tls_key_file;     // its key, PEM
  std::string tls_server_name;  // optional override of the name checked in the certificate
};

// Reads a token file (trailing whitespace trimmed). False with `error` set when unreadable/empty.
bool ReadTokenFile(const std::string& path, std::string* token, std::string* error);

// A channel to `target` with the options applied; null with `error` set on a bad option.
std::shared_ptr<grpc::Channel> CreateChannel(const std::string& target,
                                             const CredentialOptions& options,
                                             grpc::ChannelArguments args, std::string* error);

}  // namespace affordance::client
