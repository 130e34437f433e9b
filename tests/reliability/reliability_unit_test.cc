// Unit tests of the daemon's support pieces: authorization, metrics rendering, the metrics HTTP
// endpoint (over loopback), the progress-gated watchdog and the security/metrics config keys.
#include <arpa/inet.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "../server/daemon_process.h"
#include "config/config_loader.h"
#include "core/util/printable.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "reliability_helpers.h"
#include "server/auth.h"
#include "server/connection_gate.h"
#include "server/metrics.h"
#include "server/metrics_http.h"
#include "server/notify.h"

namespace affordance::server {
namespace {

using affordance::testing::TempDir;
using affordance::testing::WriteFile;

TEST(Auth, MethodsNeedTheirLevelAndUnknownOnesNeedWrite) {
  EXPECT_EQ(RequiredAccess("Classify"), Access::kRead);
  EXPECT_EQ(RequiredAccess("/affordance.v1.Affordance/ClassifyScene"), Access::kRead);
  EXPECT_EQ(RequiredAccess("ListInstances"), Access::kRead);
  EXPECT_EQ(RequiredAccess("GetInstance"), Access::kRead);
  EXPECT_EQ(RequiredAccess("GetStatus"), Access::kRead);
  EXPECT_EQ(RequiredAccess("Teach"), Access::kWrite);
  EXPECT_EQ(RequiredAccess("Forget"), Access::kWrite);
  EXPECT_EQ(RequiredAccess("/affordance.v1.Affordance/Backup"), Access::kWrite);
  EXPECT_EQ(RequiredAccess("Capture"), Access::kCapture);  // the camera, not the base
  EXPECT_EQ(RequiredAccess("SomethingNew"), Access::kWrite);
}

TEST(Auth, ConstantTimeEqualsIsEquality) {
  EXPECT_TRUE(ConstantTimeEquals("secret", "secret"));
  EXPECT_FALSE(ConstantTimeEquals("secret", "secreT"));
  EXPECT_FALSE(ConstantTimeEquals("secret", "secret2"));
  EXPECT_FALSE(ConstantTimeEquals("secret", "secre"));
  EXPECT_FALSE(ConstantTimeEquals("secret", ""));
  EXPECT_TRUE(ConstantTimeEquals("", ""));
}

TEST(Auth, PeerHostDropsThePort) {
  EXPECT_EQ(PeerHost("ipv4:127.0.0.1:5555"), "ipv4:127.0.0.1");
  EXPECT_EQ(PeerHost("ipv6:[::1]:5555"), "ipv6:[::1]");
  EXPECT_EQ(PeerHost("unix:/run/a.sock"), "unix:/run/a.sock");
}

TEST(Auth, TokensComeFromFilesOrTheCredentialsDirectory) {
  TempDir dir;
  WriteFile(dir.File("w"), "write-secret\n");
  WriteFile(dir.File("write_token"), "from-systemd");
  WriteFile(dir.File("read_token"), "read-from-systemd\r\n");
  SecurityConfig security;
  security.write_token_file = dir.File("w");
  auto tokens = LoadTokens(security, dir.path().c_str());
  ASSERT_TRUE(tokens.ok()) << tokens.status().message();
  EXPECT_EQ(tokens->write, "write-secret");  // the configured file wins
  EXPECT_EQ(tokens->read, "read-from-systemd");

  auto none = LoadTokens(SecurityConfig{}, nullptr);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->read || none->write);

  WriteFile(dir.File("empty"), " \n");
  security.write_token_file = dir.File("empty");
  EXPECT_EQ(LoadTokens(security, nullptr).status().code(), core::StatusCode::kInvalidArgument);
  security.write_token_file = dir.File("missing");
  EXPECT_EQ(LoadTokens(security, nullptr).status().code(), core::StatusCode::kNotFound);
}

TEST(Auth, DecisionsFollowTheLevels) {
  Tokens tokens;
  tokens.read = "r-token";
  tokens.write = "w-token";
  CallGuard guard(tokens, 0);
  using Code = grpc::StatusCode;
  auto code = [&](const char* method, std::optional<std::string_view> header) {
    return guard.Authorize(method, header).error_code();
  };
  EXPECT_EQ(code("Teach", std::nullopt), Code::UNAUTHENTICATED);
  EXPECT_EQ(code("Teach", "Basic w-token"), Code::UNAUTHENTICATED);
  EXPECT_EQ(code("Teach", "Bearer "), Code::UNAUTHENTICATED);
  EXPECT_EQ(code("Teach", "Bearer r-token"), Code::PERMISSION_DENIED);  // insufficient
  EXPECT_EQ(code("Teach", "Bearer w-token2"), Code::PERMISSION_DENIED);
  EXPECT_EQ(code("Teach", "Bearer w-token"), Code::OK);
  EXPECT_EQ(code("Classify", "Bearer r-token"), Code::OK);
  EXPECT_EQ(code("Classify", "Bearer w-token"), Code::OK);  // write implies read
  EXPECT_EQ(code("Classify", std::nullopt), Code::UNAUTHENTICATED);
  EXPECT_EQ(code("GetStatus", "Bearer nope"), Code::PERMISSION_DENIED);
  // No detail leaks into the message.
  const grpc::Status denied = guard.Authorize("Teach", "Bearer r-token");
  EXPECT_EQ(denied.error_message().find("r-token"), std::string::npos);
  EXPECT_EQ(denied.error_message().find("w-token"), std::string::npos);

  // Only a write token: reads are open.
  CallGuard write_only(Tokens{std::nullopt, "w"}, 0);
  EXPECT_TRUE(write_only.Authorize("Classify", std::nullopt).ok());
  EXPECT_EQ(write_only.Authorize("Forget", std::nullopt).error_code(), Code::UNAUTHENTICATED);
  // Only a read token: writes are never more open than reads.
  CallGuard read_only(Tokens{"r", std::nullopt}, 0);
  EXPECT_EQ(read_only.Authorize("Teach", std::nullopt).error_code(), Code::UNAUTHENTICATED);
  EXPECT_TRUE(read_only.Authorize("Teach", "Bearer r").ok());
  // Nothing configured: open; rotation takes effect for later calls.
  CallGuard open(Tokens{}, 0);
  EXPECT_TRUE(open.Authorize("Teach", std::nullopt).ok());
  open.ReplaceTokens(Tokens{std::nullopt, "new"});
  EXPECT_EQ(open.Authorize("Teach", std::nullopt).error_code(), Code::UNAUTHENTICATED);
  EXPECT_TRUE(open.Authorize("Teach", "Bearer new").ok());
}

TEST(Auth, TheCameraFollowsTheRoleTable) {
  using Code = grpc::StatusCode;
  Tokens tokens;
  tokens.read = "r";
  tokens.write = "w";
  CallGuard defaults(tokens, 0);
  EXPECT_EQ(defaults.Authorize(Access::kCapture, "Bearer r").error_code(), Code::PERMISSION_DENIED);
  EXPECT_TRUE(defaults.Authorize(Access::kCapture, "Bearer w").ok());
  EXPECT_TRUE(defaults.Authorize(Access::kRead, "Bearer r").ok());
  tokens.read_rights |= RightOf(Access::kCapture);
  CallGuard camera_for_readers(tokens, 0);
  EXPECT_TRUE(camera_for_readers.Authorize(Access::kCapture, "Bearer r").ok());
  EXPECT_EQ(camera_for_readers.Authorize(Access::kWrite, "Bearer r").error_code(),
            Code::PERMISSION_DENIED);
  tokens.write_rights &= ~RightOf(Access::kCapture);
  tokens.read_rights = kDefaultReadRights;
  CallGuard no_camera(tokens, 0);
  EXPECT_EQ(no_camera.Authorize(Access::kCapture, "Bearer w").error_code(),
            Code::PERMISSION_DENIED);

  auto parsed = ParseRights({"read", "capture"});
  ASSERT_TRUE(parsed.ok());
  EXPECT_EQ(*parsed, RightOf(Access::kRead) | RightOf(Access::kCapture));
  EXPECT_EQ(ParseRights({"read", "root"}).status().code(), core::StatusCode::kInvalidArgument);
  // The config validates the table as the daemon will read it.
  auto config = config::ParseDaemonConfig("security: {read_token_rights: [read, camera]}\n");
  ASSERT_TRUE(config.ok());
  EXPECT_FALSE(config::ValidateDaemonConfig(*config).ok());
  config = config::ParseDaemonConfig("security: {write_token_rights: [read, capture]}\n");
  ASSERT_TRUE(config.ok());
  EXPECT_NE(config::ValidateDaemonConfig(*config).message().find("must include read and write"),
            std::string::npos);
}

TEST(Auth, BearerSchemeIsCaseInsensitiveTheTokenIsNot) {
  CallGuard guard(Tokens{std::nullopt, "Tok"}, 0);
  for (const char* header : {"Bearer Tok", "bearer Tok", "BEARER Tok", "bEaReR Tok"}) {
    EXPECT_TRUE(guard.Authorize(Access::kWrite, header).ok()) << header;
  }
  EXPECT_EQ(guard.Authorize(Access::kWrite, "Bearer tok").error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(guard.Authorize(Access::kWrite, "BearerTok").error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
}

TEST(Printable, EscapesControlsKeepsUtf8AndBoundsLength) {
  EXPECT_EQ(core::Printable("box"), "box");
  EXPECT_EQ(core::Printable("a\nb\x1b[2J"), "a\\x0ab\\x1b[2J");
  EXPECT_EQ(core::Printable("back\\slash"), "back\\\\slash");
  EXPECT_EQ(core::Printable("K\xc3\xbc"
                            "che"),
            "K\xc3\xbc"
            "che");  // U+00FC passes
  EXPECT_EQ(core::Printable("\xc2\x9b"
                            "31m"),
            "\\xc2\\x9b31m");                                     // C1 CSI does not
  EXPECT_EQ(core::Printable("\xc3"), "\\xc3");                    // truncated UTF-8
  EXPECT_EQ(core::Printable("\xe0\x80\xaf"), "\\xe0\\x80\\xaf");  // overlong
  EXPECT_EQ(core::Printable(std::string(1000, 'x'), 10), "xxxxxxxxxx...(1000 bytes)");
  EXPECT_EQ(core::Printable("quoted 'a\\x0a'\n", 64, /*escape_backslash=*/false),
            "quoted 'a\\x0a'\\x0a");
  EXPECT_TRUE(
      core::HasNoControlCharacters("K\xc3\xbc"
                                   "che left"));
  EXPECT_FALSE(core::HasNoControlCharacters("a\tb"));
  EXPECT_FALSE(core::HasNoControlCharacters("a\x7f"));
}

// A gRPC server with a (synchronous, unimplemented) service and no listening port of its own.
std::unique_ptr<grpc::Server> ServerWithoutPorts() {
  static grpc::health::v1::Health::Service service;
  grpc::ServerBuilder builder;
  builder.RegisterService(&service);
  return builder.BuildAndStart();
}

int ConnectLoopback(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  return fd;
}

// True when the server side ended the connection within `ms`: the client reads the end of the
// stream (after whatever gRPC sent first, its SETTINGS frame).
bool ClosedByServer(int fd, int ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd p{fd, POLLIN, 0};
    if (left.count() <= 0 || poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
    char buffer[256];
    if (recv(fd, buffer, sizeof(buffer), MSG_DONTWAIT) <= 0) return true;
  }
}

// The client side of an HTTP/2 connection's first bytes: a connection that has sent something.
void SendPreface(int fd) {
  const std::string preface = "PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n";
  ASSERT_EQ(send(fd, preface.data(), preface.size(), MSG_NOSIGNAL),
            static_cast<ssize_t>(preface.size()));
}

TEST(ConnectionGate, CapsShedsEvictsTheIdlestAndNamesPeers) {
  std::unique_ptr<grpc::Server> server = ServerWithoutPorts();
  ASSERT_TRUE(server);
  ConnectionGateOptions options;
  options.max_connections = 4;
  options.min_idle_to_evict = std::chrono::milliseconds(2000);
  options.silent_timeout = std::chrono::seconds(60);
  options.defer_accept = std::chrono::seconds(0);  // the gate's own policy, not the kernel's
  auto gate = ConnectionGate::Listen("127.0.0.1:0", options);
  ASSERT_TRUE(gate.ok()) << gate.status().ToString();
  (*gate)->Start(server.get());
  // Three connections that have spoken and one that never does (it waits in the pending stage).
  std::vector<int> talkers;
  for (int i = 0; i < 3; ++i) {
    talkers.push_back(ConnectLoopback((*gate)->port()));
    SendPreface(talkers.back());
  }
  const int silent = ConnectLoopback((*gate)->port());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ((*gate)->stats().open, 3);
  EXPECT_EQ((*gate)->stats().pending, 1);
  // At the cap, the connection waiting longest without a word makes room first.
  const int newcomer = ConnectLoopback((*gate)->port());
  SendPreface(newcomer);
  EXPECT_TRUE(ClosedByServer(silent, 2000));
  EXPECT_EQ((*gate)->stats().shed, 1u);
  // Every connection has spoken and is younger than min_idle_to_evict: the next one is shed.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const int shed = ConnectLoopback((*gate)->port());
  SendPreface(shed);
  EXPECT_TRUE(ClosedByServer(shed, 2000));
  EXPECT_EQ((*gate)->stats().shed, 2u);
  // Once they have been silent long enough, the idlest (the oldest talker) makes room.
  std::this_thread::sleep_for(std::chrono::milliseconds(2100));
  const char settings[9] = {0, 0, 0, 4, 0, 0, 0, 0, 0};  // an empty SETTINGS frame
  ASSERT_EQ(send(newcomer, settings, sizeof(settings), MSG_NOSIGNAL), 9);  // busy, talkers idle
  const int admitted = ConnectLoopback((*gate)->port());
  SendPreface(admitted);
  EXPECT_FALSE(ClosedByServer(admitted, 300));
  int evicted = 0;
  for (int fd : talkers) evicted += ClosedByServer(fd, 1000);
  EXPECT_EQ(evicted, 1);
  EXPECT_FALSE(ClosedByServer(newcomer, 100));
  EXPECT_EQ((*gate)->stats().evicted, 1u);
  EXPECT_EQ((*gate)->stats().accepted, 5u);

  // gRPC names such connections "fd:N"; the gate maps them back to the accepted address.
  sockaddr_in local{};
  socklen_t len = sizeof(local);
  getsockname(admitted, reinterpret_cast<sockaddr*>(&local), &len);
  const std::string expected = "ipv4:127.0.0.1:" + std::to_string(ntohs(local.sin_port));
  bool resolved = false;
  for (int fd = 0; fd < 4096 && !resolved; ++fd) {
    resolved = (*gate)->ResolvePeer("fd:" + std::to_string(fd)) == expected;
  }
  EXPECT_TRUE(resolved);
  EXPECT_EQ((*gate)->ResolvePeer("ipv4:10.0.0.1:5"), "ipv4:10.0.0.1:5");
  for (int fd : talkers) close(fd);
  for (int fd : {silent, newcomer, shed, admitted}) close(fd);
  (*gate)->Stop();
  server->Shutdown();
}

TEST(ConnectionGate, ShutsConnectionsThatSendNothing) {
  std::unique_ptr<grpc::Server> server = ServerWithoutPorts();
  ASSERT_TRUE(server);
  ConnectionGateOptions options;
  options.silent_timeout = std::chrono::milliseconds(300);
  options.defer_accept = std::chrono::seconds(0);
  auto gate = ConnectionGate::Listen("127.0.0.1:0", options);
  ASSERT_TRUE(gate.ok());
  (*gate)->Start(server.get());
  const int silent = ConnectLoopback((*gate)->port());
  EXPECT_TRUE(ClosedByServer(silent, 3000));
  EXPECT_EQ((*gate)->stats().expired, 1u);
  EXPECT_EQ((*gate)->stats().accepted, 0u);  // never handed to gRPC
  close(silent);
  EXPECT_EQ(ConnectionGate::Listen("999.1.1.1:1", options).status().code(),
            core::StatusCode::kInvalidArgument);
  EXPECT_EQ(ConnectionGate::Listen("127.0.0.1:" + std::to_string((*gate)->port()), options)
                .status()
                .code(),
            core::StatusCode::kUnavailable);  // taken, and no SO_REUSEPORT
  (*gate)->Stop();
  server->Shutdown();
}

TEST(ConnectionGate, SilentConnectionsNeverReachGrpcWithDeferredAccept) {
  std::unique_ptr<grpc::Server> server = ServerWithoutPorts();
  ASSERT_TRUE(server);
  auto gate = ConnectionGate::Listen("127.0.0.1:0", ConnectionGateOptions{});
  ASSERT_TRUE(gate.ok());
  (*gate)->Start(server.get());
  std::vector<int> silent;
  for (int i = 0; i < 50; ++i) silent.push_back(ConnectLoopback((*gate)->port()));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ((*gate)->stats().accepted, 0u);  // connected, from the client's side, yet not here
  const int talker = ConnectLoopback((*gate)->port());
  SendPreface(talker);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ((*gate)->stats().accepted, 1u);
  EXPECT_EQ((*gate)->stats().open, 1);
  for (int fd : silent) close(fd);
  close(talker);
  (*gate)->Stop();
  server->Shutdown();
}

TEST(Metrics, RendersCountersCumulativeHistogramsAndGauges) {
  Metrics metrics;
  for (double s : {0.0005, 0.003, 0.2, 100.0}) {
    metrics.CallStarted();
    metrics.CallFinished("/affordance.v1.Affordance/Teach", grpc::StatusCode::OK, s);
  }
  metrics.CallStarted();
  metrics.CallFinished("/affordance.v1.Affordance/Teach", grpc::StatusCode::RESOURCE_EXHAUSTED,
                       0.001);
  metrics.CallStarted();  // one still in flight
  metrics.AddGauge("affordanced_knowledge_base_instances", "Instances.", [] { return 42.0; });
  const std::string text = metrics.Render();
  const std::string m = "method=\"affordance.v1.Affordance/Teach\"";
  EXPECT_NE(text.find("affordanced_requests_total{" + m + ",code=\"OK\"} 4\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("affordanced_requests_total{" + m + ",code=\"RESOURCE_EXHAUSTED\"} 1\n"),
            std::string::npos);
  EXPECT_NE(text.find("affordanced_rejected_total 1\n"), std::string::npos);
  // Buckets are cumulative: 0.001 holds 0.0005 and the 0.001 call; 0.005 adds 0.003; 30 adds 0.2.
  EXPECT_NE(text.find("_bucket{" + m + ",le=\"0.001\"} 2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("_bucket{" + m + ",le=\"0.005\"} 3\n"), std::string::npos);
  EXPECT_NE(text.find("_bucket{" + m + ",le=\"30\"} 4\n"), std::string::npos);
  EXPECT_NE(text.find("_bucket{" + m + ",le=\"+Inf\"} 5\n"), std::string::npos);
  EXPECT_NE(text.find("affordanced_request_duration_seconds_count{" + m + "} 5\n"),
            std::string::npos);
  EXPECT_NE(text.find("affordanced_requests_in_flight 1\n"), std::string::npos);
  EXPECT_NE(text.find("affordanced_knowledge_base_instances 42\n"), std::string::npos);
  EXPECT_EQ(metrics.CountWithCode(grpc::StatusCode::RESOURCE_EXHAUSTED), 1u);
}

TEST(Metrics, KinectConnectedGaugeFollowsTheProcessWideState) {
  Metrics metrics;
  EXPECT_NE(metrics.Render().find("# TYPE affordanced_kinect_connected gauge\n"),
            std::string::npos);
  EXPECT_NE(metrics.Render().find("\naffordanced_kinect_connected 0\n"), std::string::npos);
  SetKinectConnected(true);
  EXPECT_NE(metrics.Render().find("\naffordanced_kinect_connected 1\n"), std::string::npos);
  EXPECT_NE(Metrics().Render().find("\naffordanced_kinect_connected 1\n"), std::string::npos);
  SetKinectConnected(false);
  EXPECT_NE(metrics.Render().find("\naffordanced_kinect_connected 0\n"), std::string::npos);
}

// One HTTP exchange with 127.0.0.1:port; returns the whole response.
std::string HttpExchange(int port, const std::string& request) {
  const int fd = testing::ConnectRaw(port);
  if (fd < 0) return "connect failed";
  if (!request.empty()) (void)!send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  shutdown(fd, SHUT_WR);
  std::string response;
  char buffer[4096];
  ssize_t n;
  while ((n = recv(fd, buffer, sizeof(buffer), 0)) > 0) response.append(buffer, n);
  close(fd);
  return response;
}

TEST(MetricsHttp, ServesMetricsAndRefusesEverythingElse) {
  auto server = MetricsHttpServer::Start("127.0.0.1:0", [] { return std::string("up 1\n"); });
  ASSERT_TRUE(server.ok()) << server.status().message();
  const int port = (*server)->port();
  ASSERT_GT(port, 0);
  const std::string ok = HttpExchange(port, "GET /metrics HTTP/1.0\r\n\r\n");
  EXPECT_EQ(ok.rfind("HTTP/1.0 200 OK\r\n", 0), 0u) << ok;
  EXPECT_NE(ok.find("Content-Type: text/plain; version=0.0.4"), std::string::npos);
  EXPECT_NE(ok.find("Content-Length: 5\r\n"), std::string::npos);
  EXPECT_EQ(ok.substr(ok.size() - 5), "up 1\n");
  EXPECT_EQ(
      HttpExchange(port, "GET /metrics?x=1 HTTP/1.1\r\nHost: a\r\n\r\n").rfind("HTTP/1.0 200", 0),
      0u);
  EXPECT_EQ(HttpExchange(port, "GET / HTTP/1.0\r\n\r\n").rfind("HTTP/1.0 404", 0), 0u);
  EXPECT_EQ(HttpExchange(port, "POST /metrics HTTP/1.0\r\n\r\n").rfind("HTTP/1.0 405", 0), 0u);
  EXPECT_EQ(HttpExchange(port, "garbage\r\n\r\n").rfind("HTTP/1.0 400", 0), 0u);
  EXPECT_EQ(HttpExchange(port, "").rfind("HTTP/1.0 400", 0), 0u);
  EXPECT_EQ(HttpExchange(port, std::string(20000, 'A')).rfind("HTTP/1.0 400", 0), 0u);
  const std::string head = HttpExchange(port, "HEAD /metrics HTTP/1.0\r\n\r\n");
  EXPECT_EQ(head.find("up 1"), std::string::npos);
  // Still serving after the abuse; a taken port is a clear error.
  EXPECT_EQ(HttpExchange(port, "GET /metrics HTTP/1.0\r\n\r\n").rfind("HTTP/1.0 200", 0), 0u);
  auto second = MetricsHttpServer::Start("127.0.0.1:" + std::to_string(port), [] { return ""; });
  EXPECT_FALSE(second.ok());
  EXPECT_FALSE(MetricsHttpServer::Start("nonsense", [] { return ""; }).ok());
}

TEST(Watchdog, PingsOnlyWhileTheCheckMakesProgress) {
  std::atomic<bool> healthy{true};
  std::atomic<int> pings{0};
  auto heartbeat = std::make_shared<Heartbeat>();
  {
    Watchdog watchdog(
        std::chrono::milliseconds(200), heartbeat,
        [&healthy] {
          while (!healthy) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // wedged
          return true;
        },
        [&pings](const std::string& state) {
          if (state == "WATCHDOG=1") ++pings;
        });
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    EXPECT_GE(pings.load(), 2);  // every 50 ms while healthy
    healthy = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // > interval/2: stale
    const int wedged = pings.load();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_EQ(pings.load(), wedged);  // no pings while no progress
    healthy = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_GT(pings.load(), wedged);  // progress again: pings resume
  }
}

TEST(ConfigSecurity, KeysParseResolveAndValidate) {
  auto config = config::ParseDaemonConfig(
      "security: {write_token_file: w, tls_cert_file: c.pem, tls_key_file: /k.pem}\n"
      "metrics: {listen: ''}\nlimits: {max_concurrent_per_peer: 3}\n",
      "/etc/aff");
  ASSERT_TRUE(config.ok()) << config.status().message();
  EXPECT_EQ(config->security.write_token_file, "/etc/aff/w");
  EXPECT_EQ(config->security.tls_cert_file, "/etc/aff/c.pem");
  EXPECT_EQ(config->security.tls_key_file, "/k.pem");
  EXPECT_EQ(config->metrics.listen, "");
  EXPECT_EQ(config->limits.max_concurrent_per_peer, 3);
  EXPECT_TRUE(config::ValidateDaemonConfig(*config).ok());

  DaemonConfig defaults;
  EXPECT_EQ(defaults.metrics.listen, "127.0.0.1:9464");
  DaemonConfig bad = defaults;
  bad.security.tls_cert_file = "c.pem";  // no key
  EXPECT_FALSE(config::ValidateDaemonConfig(bad).ok());
  bad = defaults;
  bad.security.tls_client_ca_file = "ca.pem";  // mTLS without a server certificate
  EXPECT_FALSE(config::ValidateDaemonConfig(bad).ok());
  bad = defaults;
  bad.metrics.listen = "9464";
  EXPECT_FALSE(config::ValidateDaemonConfig(bad).ok());
  bad = defaults;
  bad.limits.max_concurrent_per_peer = -1;
  EXPECT_FALSE(config::ValidateDaemonConfig(bad).ok());
  EXPECT_FALSE(config::ParseDaemonConfig("security: {token: x}\n", "").ok());  // unknown key

  // The shipped file states the defaults of the new sections.
  auto shipped =
      config::LoadDaemonConfigFile(std::string(TEST_DATA_DIR) + "/../../config/affordanced.yaml");
  ASSERT_TRUE(shipped.ok()) << shipped.status().message();
  EXPECT_EQ(shipped->metrics.listen, defaults.metrics.listen);
  EXPECT_EQ(shipped->limits.max_concurrent_per_peer, defaults.limits.max_concurrent_per_peer);
  EXPECT_TRUE(shipped->security.write_token_file.empty());
  EXPECT_TRUE(shipped->security.tls_cert_file.empty());
}

}  // namespace
}  // namespace affordance::server
