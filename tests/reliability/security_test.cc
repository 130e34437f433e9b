// Token authorization, TLS, mutual TLS and per-peer limits on the real daemon over loopback.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <thread>

#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"
#include "reliability_helpers.h"

namespace affordance::testing {
namespace {

using Code = grpc::StatusCode;

const std::string kWrite = "w-0123456789abcdef";
const std::string kRead = "r-fedcba9876543210";

class SecurityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    clouds_ = SampleClouds();
    ASSERT_GE(clouds_.size(), 2u);
    WriteFile(dir_.File("write_token"), kWrite + "\n");
    WriteFile(dir_.File("read_token"), kRead + "\n");
    WriteFile(dir_.File("wrong_token"), "w-0123456789abcdeX\n");
  }
  client::CredentialOptions As(const std::string& token_file) const {
    client::CredentialOptions o;
    if (!token_file.empty()) o.token_file = dir_.File(token_file);
    return o;
  }
  grpc::StatusCode TeachAs(const Daemon& d, const std::string& token_file,
                           std::string* message = nullptr) {
    auto stub = v1::Affordance::NewStub(d.Channel(As(token_file)));
    v1::TeachResponse response;
    const grpc::Status s = TeachBytes(*stub, clouds_[0], "box", &response);
    if (message) *message = s.error_message();
    return s.error_code();
  }
  grpc::StatusCode ClassifyAs(const Daemon& d, const std::string& token_file) {
    auto stub = v1::Affordance::NewStub(d.Channel(As(token_file)));
    v1::ClassifyRequest request;
    request.mutable_cloud()->set_file(clouds_[1]);
    v1::ClassifyResponse response;
    return stub->Classify(Deadline().get(), request, &response).error_code();
  }
  std::int64_t Instances(const Daemon& d) {
    auto stub = v1::Affordance::NewStub(d.Channel(As("write_token")));
    v1::GetStatusResponse status;
    EXPECT_TRUE(stub->GetStatus(Deadline().get(), {}, &status).ok());
    return status.instances();
  }

  TempDir dir_;
  std::vector<std::string> clouds_;
};

TEST_F(SecurityTest, TokensGateEveryLevelAndHealthAndReflectionStayOpen) {
  Daemon daemon(dir_.path(),
                "seed_manifest: ''\nmetrics: {listen: ''}\nsecurity:\n"
                "  write_token_file: write_token\n"
                "  read_token_file: read_token\n");
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();  // health needs no token

  std::string message;
  EXPECT_EQ(TeachAs(daemon, "", &message), Code::UNAUTHENTICATED);
  EXPECT_EQ(message, "authentication required");
  EXPECT_EQ(TeachAs(daemon, "read_token", &message), Code::PERMISSION_DENIED);
  EXPECT_EQ(message, "permission denied");
  EXPECT_EQ(TeachAs(daemon, "wrong_token"), Code::PERMISSION_DENIED);
  EXPECT_EQ(Instances(daemon), 0);  // refused calls changed nothing
  EXPECT_EQ(TeachAs(daemon, "write_token"), Code::OK);
  EXPECT_EQ(Instances(daemon), 1);

  EXPECT_EQ(ClassifyAs(daemon, ""), Code::UNAUTHENTICATED);
  EXPECT_EQ(ClassifyAs(daemon, "wrong_token"), Code::PERMISSION_DENIED);
  EXPECT_EQ(ClassifyAs(daemon, "read_token"), Code::OK);
  EXPECT_EQ(ClassifyAs(daemon, "write_token"), Code::OK);  // write implies read
  {
    auto stub = v1::Affordance::NewStub(daemon.Channel(As("")));
    v1::GetStatusResponse status;
    EXPECT_EQ(stub->GetStatus(Deadline().get(), {}, &status).error_code(), Code::UNAUTHENTICATED);
    grpc::Status listed;
    ListIds(*stub, &listed);
    EXPECT_EQ(listed.error_code(), Code::UNAUTHENTICATED);
    v1::ForgetRequest forget;
    forget.set_label("box");
    v1::ForgetResponse forgotten;
    EXPECT_EQ(stub->Forget(Deadline().get(), forget, &forgotten).error_code(),
              Code::UNAUTHENTICATED);
    v1::BackupRequest backup;
    backup.set_destination_path(dir_.File("backup.db"));
    v1::BackupResponse backed_up;
    auto reader = v1::Affordance::NewStub(daemon.Channel(As("read_token")));
    EXPECT_EQ(reader->Backup(Deadline().get(), backup, &backed_up).error_code(),
              Code::PERMISSION_DENIED);
    EXPECT_FALSE(std::filesystem::exists(dir_.File("backup.db")));
  }
  {  // reflection needs no token
    auto stub = grpc::reflection::v1alpha::ServerReflection::NewStub(daemon.Channel(As("")));
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    auto stream = stub->ServerReflectionInfo(&context);
    grpc::reflection::v1alpha::ServerReflectionRequest request;
    request.set_list_services("");
    ASSERT_TRUE(stream->Write(request));
    stream->WritesDone();
    grpc::reflection::v1alpha::ServerReflectionResponse response;
    ASSERT_TRUE(stream->Read(&response));
    bool found = false;
    for (const auto& s : response.list_services_response().service()) {
      found |= s.name() == "affordance.v1.Affordance";
    }
    EXPECT_TRUE(found);
    EXPECT_TRUE(stream->Finish().ok());
  }
  // The tokens never reach the log.
  EXPECT_EQ(daemon.log().find(kWrite), std::string::npos);
  EXPECT_EQ(daemon.log().find(kRead), std::string::npos);

  // SIGHUP rotates: the old write token stops working, the new one works.
  WriteFile(dir_.File("old_write"), kWrite + "\n");
  WriteFile(dir_.File("write_token"), "rotated-token\n");
  daemon.Signal(SIGHUP);
  grpc::StatusCode old_code = Code::OK;
  for (int i = 0; i < 100 && old_code == Code::OK; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    old_code = TeachAs(daemon, "old_write");
  }
  EXPECT_EQ(old_code, Code::PERMISSION_DENIED);
  EXPECT_EQ(TeachAs(daemon, "write_token"), Code::OK);
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0) << daemon.log();
}

TEST_F(SecurityTest, SystemdCredentialsDirectorySuppliesTheTokens) {
  TempDir credentials;
  WriteFile(credentials.File("write_token"), kWrite);
  Daemon daemon(dir_.path(), "seed_manifest: ''\nmetrics: {listen: ''}\n");
  daemon.set_environment({{"CREDENTIALS_DIRECTORY", credentials.path()}});
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  EXPECT_EQ(TeachAs(daemon, ""), Code::UNAUTHENTICATED);
  EXPECT_EQ(TeachAs(daemon, "write_token"), Code::OK);
  EXPECT_EQ(ClassifyAs(daemon, ""), Code::OK);  // no read token: reads open
}

TEST_F(SecurityTest, MissingTokenFileRefusesToStart) {
  Daemon daemon(dir_.path(),
                "seed_manifest: ''\nmetrics: {listen: ''}\n"
                "security: {write_token_file: nowhere}\n");
  daemon.Start();
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 1);
  EXPECT_NE(daemon.log().find("cannot read token file"), std::string::npos) << daemon.log();
}

bool HaveOpenssl() { return std::system("command -v openssl >/dev/null 2>&1") == 0; }

// A self-signed EC certificate for localhost/127.0.0.1 (it is its own CA).
bool MakeCertificate(const TempDir& dir, const std::string& name) {
  const std::string command =
      "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 1 "
      "-subj /CN=localhost -addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
      dir.File(name + ".key") + " -out " + dir.File(name + ".pem") + " >/dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

TEST_F(SecurityTest, TlsAndMutualTls) {
  if (!HaveOpenssl()) GTEST_SKIP() << "openssl CLI not installed";
  ASSERT_TRUE(MakeCertificate(dir_, "server"));
  ASSERT_TRUE(MakeCertificate(dir_, "client"));
  ASSERT_TRUE(MakeCertificate(dir_, "stranger"));
  client::CredentialOptions tls;
  tls.tls_ca_file = dir_.File("server.pem");
  tls.tls_server_name = "localhost";
  tls.token_file = dir_.File("write_token");
  {
    Daemon daemon(dir_.path(),
                  "seed_manifest: ''\nmetrics: {listen: ''}\nsecurity:\n"
                  "  write_token_file: write_token\n"
                  "  tls_cert_file: server.pem\n"
                  "  tls_key_file: server.key\n");
    daemon.set_channel_options(tls);
    daemon.Start();
    ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
    auto stub = daemon.Stub();
    v1::TeachResponse taught;
    EXPECT_TRUE(TeachBytes(*stub, clouds_[0], "box", &taught).ok());
    // Plaintext clients cannot talk to it; TLS without the token is unauthenticated.
    auto plain = v1::Affordance::NewStub(daemon.Channel(As("write_token")));
    EXPECT_EQ(TeachBytes(*plain, clouds_[0], "box", &taught).error_code(), Code::UNAVAILABLE);
    client::CredentialOptions no_token = tls;
    no_token.token_file.clear();
    auto anonymous = v1::Affordance::NewStub(daemon.Channel(no_token));
    EXPECT_EQ(TeachBytes(*anonymous, clouds_[0], "box", &taught).error_code(),
              Code::UNAUTHENTICATED);
    daemon.Signal(SIGTERM);
    EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0);
  }
  {
    TempDir other;
    Daemon daemon(other.path(),
                  "seed_manifest: ''\nmetrics: {listen: ''}\nsecurity:\n"
                  "  tls_cert_file: " +
                      dir_.File("server.pem") + "\n" +
                      "  tls_key_file: " + dir_.File("server.key") + "\n" +
                      "  tls_client_ca_file: " + dir_.File("client.pem") + "\n");
    client::CredentialOptions mutual = tls;
    mutual.token_file.clear();
    mutual.tls_cert_file = dir_.File("client.pem");
    mutual.tls_key_file = dir_.File("client.key");
    daemon.set_channel_options(mutual);
    daemon.Start();
    ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
    v1::TeachResponse taught;
    EXPECT_TRUE(TeachBytes(*daemon.Stub(), clouds_[0], "box", &taught).ok());
    client::CredentialOptions without_cert = mutual;
    without_cert.tls_cert_file.clear();
    without_cert.tls_key_file.clear();
    EXPECT_EQ(TeachBytes(*v1::Affordance::NewStub(daemon.Channel(without_cert)), clouds_[0], "box",
                         &taught)
                  .error_code(),
              Code::UNAVAILABLE);
    client::CredentialOptions stranger = mutual;
    stranger.tls_cert_file = dir_.File("stranger.pem");
    stranger.tls_key_file = dir_.File("stranger.key");
    EXPECT_EQ(
        TeachBytes(*v1::Affordance::NewStub(daemon.Channel(stranger)), clouds_[0], "box", &taught)
            .error_code(),
        Code::UNAVAILABLE);
  }
}

TEST_F(SecurityTest, PerPeerLimitRefusesExcessWithResourceExhausted) {
  Daemon daemon(dir_.path(),
                "seed_manifest: ''\nmetrics: {listen: ''}\n"
                "limits: {max_concurrent_per_peer: 1}\n");
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  for (const auto& c : clouds_) {
    v1::TeachResponse taught;
    ASSERT_TRUE(TeachBytes(*stub, c, "box", &taught).ok());
  }
  // Concurrent calls from one host: beyond one in flight they are refused, never queued or lost.
  int ok = 0, exhausted = 0, other = 0;
  for (int round = 0; round < 10 && (ok == 0 || exhausted == 0); ++round) {
    std::vector<std::thread> threads;
    std::vector<grpc::StatusCode> codes(6);
    for (int t = 0; t < 6; ++t) {
      threads.emplace_back([&, t] {
        auto s = daemon.Stub();
        v1::ClassifyRequest request;
        request.mutable_cloud()->set_file(clouds_[t % clouds_.size()]);
        v1::ClassifyResponse response;
        codes[t] = s->Classify(Deadline().get(), request, &response).error_code();
      });
    }
    for (auto& t : threads) t.join();
    for (auto c : codes) {
      ok += c == Code::OK;
      exhausted += c == Code::RESOURCE_EXHAUSTED;
      other += c != Code::OK && c != Code::RESOURCE_EXHAUSTED;
    }
  }
  EXPECT_GT(ok, 0);
  EXPECT_GT(exhausted, 0);
  EXPECT_EQ(other, 0);
  // GetStatus is exempt (monitoring under load) and the slots were all released.
  v1::GetStatusResponse status;
  EXPECT_TRUE(stub->GetStatus(Deadline().get(), {}, &status).ok());
  EXPECT_EQ(status.in_flight(), 0);
}

}  // namespace
}  // namespace affordance::testing
