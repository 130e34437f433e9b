#include "server/tls_credentials.h"

#include <grpcpp/security/server_credentials.h>

#include <fstream>
#include <sstream>

namespace affordance::server {
namespace {

core::StatusOr<std::string> ReadPem(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::NotFound(std::string("cannot read ") + what + " " + path);
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find("-----BEGIN ") == std::string::npos) {
    return core::InvalidArgument(std::string(what) + " " + path + " is not PEM");
  }
  return text.str();
}

}  // namespace

core::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const SecurityConfig& security) {
  if (security.tls_cert_file.empty()) return grpc::InsecureServerCredentials();
  AFF_ASSIGN_OR_RETURN(std::string cert, ReadPem(security.tls_cert_file, "TLS certificate"));
  AFF_ASSIGN_OR_RETURN(std::string key, ReadPem(security.tls_key_file, "TLS key"));
  const bool mutual = !security.tls_client_ca_file.empty();
  grpc::SslServerCredentialsOptions options(
      mutual ? GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY
             : GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  if (mutual) {
    AFF_ASSIGN_OR_RETURN(options.pem_root_certs, ReadPem(security.tls_client_ca_file, "client CA"));
  }
  options.pem_key_cert_pairs.push_back({std::move(key), std::move(cert)});
  return grpc::SslServerCredentials(options);
}

}  // namespace affordance::server
