#include "client/credentials.h"

#include <grpcpp/support/client_interceptor.h>

#include <cctype>
#include <fstream>
#include <sstream>
#include <vector>

namespace affordance::client {
namespace {

bool ReadWhole(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream text;
  text << in.rdbuf();
  *out = text.str();
  return true;
}

class BearerInterceptor : public grpc::experimental::Interceptor {
 public:
  explicit BearerInterceptor(const std::string* value) : value_(value) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->insert({"authorization", *value_});
    }
    methods->Proceed();
  }

 private:
  const std::string* value_;
};

class BearerInterceptorFactory : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit BearerInterceptorFactory(std::string token) : value_("Bearer " + std::move(token)) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(
      grpc::experimental::ClientRpcInfo* /*info*/) override {
    return new BearerInterceptor(&value_);
  }

 private:
  const std::string value_;  // lives as long as the channel that owns the factory
};

}  // namespace

bool ReadTokenFile(const std::string& path, std::string* token, std::string* error) {
  if (!ReadWhole(path, token)) {
    *error = "cannot read token file " + path;
    return false;
  }
  while (!token->empty() && std::isspace(static_cast<unsigned char>(token->back()))) {
    token->pop_back();
  }
  if (token->empty()) {
    *error = "token file " + path + " is empty";
    return false;
  }
  return true;
}

std::shared_ptr<grpc::Channel> CreateChannel(const std::string& target,
                                             const CredentialOptions& options,
                                             grpc::ChannelArguments args, std::string* error) {
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (!options.tls_ca_file.empty()) {
    grpc::SslCredentialsOptions ssl;
    if (!ReadWhole(options.tls_ca_file, &ssl.pem_root_certs)) {
      *error = "cannot read TLS CA file " + options.tls_ca_file;
      return nullptr;
    }
    if (options.tls_cert_file.empty() != options.tls_key_file.empty()) {
      *error = "a client certificate needs both --tls-cert and --tls-key";
      return nullptr;
    }
    if (!options.tls_cert_file.empty() &&
        (!ReadWhole(options.tls_cert_file, &ssl.pem_cert_chain) ||
         !ReadWhole(options.tls_key_file, &ssl.pem_private_key))) {
      *error = "cannot read the client certificate or key";
      return nullptr;
    }
    if (!options.tls_server_name.empty()) {
      args.SetSslTargetNameOverride(options.tls_server_name);
    }
    credentials = grpc::SslCredentials(ssl);
  } else if (!options.tls_cert_file.empty()) {
    *error = "a client certificate needs --tls-ca as well";
    return nullptr;
  }
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  if (!options.token_file.empty()) {
    std::string token;
    if (!ReadTokenFile(options.token_file, &token, error)) return nullptr;
    interceptors.push_back(std::make_unique<BearerInterceptorFactory>(std::move(token)));
  }
  return grpc::experimental::CreateCustomChannelWithInterceptors(target, credentials, args,
                                                                 std::move(interceptors));
}

}  // namespace affordance::client
