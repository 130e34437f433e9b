// The daemon's Prometheus endpoint, scraped over loopback after a few calls; the Kinect gauge
// without a device (0) and, when Debian's fakenect and the shared recording exist, after a
// replayed capture (1).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "reliability_helpers.h"

namespace affordance::testing {
namespace {

std::string Scrape(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string response;
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0) {
    const std::string request = "GET /metrics HTTP/1.0\r\n\r\n";
    (void)!send(fd, request.data(), request.size(), MSG_NOSIGNAL);
    char buffer[4096];
    ssize_t n;
    while ((n = recv(fd, buffer, sizeof(buffer), 0)) > 0) response.append(buffer, n);
  }
  close(fd);
  return response;
}

// The body of a scrape (the text after the HTTP headers); empty when nothing answered.
std::string ScrapeBody(int port) {
  const std::string response = Scrape(port);
  const std::size_t end = response.find("\r\n\r\n");
  return end == std::string::npos ? std::string() : response.substr(end + 4);
}

// A daemon configuration with no seed and the metrics endpoint on 127.0.0.1:port.
std::string MetricsConfig(int port) {
  return "seed_manifest: ''\nmetrics: {listen: 127.0.0.1:" + std::to_string(port) + "}\n";
}

// The value of the sample whose name and labels are exactly `series`; -1 when absent.
double Sample(const std::string& text, const std::string& series) {
  const std::string prefix = series + " ";
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(prefix, 0) == 0) return std::stod(line.substr(prefix.size()));
  }
  return -1;
}

TEST(Metrics, ScrapeReflectsTheCalls) {
  TempDir dir;
  const int metrics_port = FreeLoopbackPort();
  Daemon daemon(dir.path(), MetricsConfig(metrics_port));
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  const auto clouds = SampleClouds();
  ASSERT_GE(clouds.size(), 2u);
  auto stub = daemon.Stub();
  v1::TeachResponse taught;
  ASSERT_TRUE(TeachBytes(*stub, clouds[0], "box", &taught).ok());
  ASSERT_TRUE(TeachBytes(*stub, clouds[1], "cylinder", &taught).ok());
  v1::ClassifyRequest classify;
  classify.mutable_cloud()->set_file(clouds[0]);
  v1::ClassifyResponse classified;
  ASSERT_TRUE(stub->Classify(Deadline().get(), classify, &classified).ok());
  v1::ForgetRequest forget;
  forget.set_id(987654);
  v1::ForgetResponse forgotten;
  ASSERT_EQ(stub->Forget(Deadline().get(), forget, &forgotten).error_code(),
            grpc::StatusCode::NOT_FOUND);

  const std::string response = Scrape(metrics_port);
  ASSERT_EQ(response.rfind("HTTP/1.0 200 OK", 0), 0u) << response;
  const std::string text = response.substr(response.find("\r\n\r\n") + 4);
  const std::string a = "method=\"affordance.v1.Affordance/";
  EXPECT_EQ(Sample(text, "affordanced_requests_total{" + a + "Teach\",code=\"OK\"}"), 2) << text;
  EXPECT_EQ(Sample(text, "affordanced_requests_total{" + a + "Classify\",code=\"OK\"}"), 1);
  EXPECT_EQ(Sample(text, "affordanced_requests_total{" + a + "Forget\",code=\"NOT_FOUND\"}"), 1);
  EXPECT_EQ(Sample(text, "affordanced_request_duration_seconds_count{" + a + "Teach\"}"), 2);
  EXPECT_EQ(
      Sample(text, "affordanced_request_duration_seconds_bucket{" + a + "Teach\",le=\"+Inf\"}"), 2);
  EXPECT_GT(Sample(text, "affordanced_request_duration_seconds_sum{" + a + "Teach\"}"), 0);
  EXPECT_EQ(Sample(text, "affordanced_knowledge_base_instances"), 2);
  EXPECT_EQ(Sample(text, "affordanced_requests_in_flight"), 0);
  EXPECT_EQ(Sample(text, "affordanced_rejected_total"), 0);
  EXPECT_EQ(Sample(text, "affordanced_serving"), 1);
  EXPECT_EQ(Sample(text, "affordanced_kinect_connected"), 0);  // no capture asked, no device
  // Health checks are counted too; no instance ids or labels appear as label values.
  EXPECT_GT(Sample(text,
                   "affordanced_requests_total{method=\"grpc.health.v1.Health/Check\","
                   "code=\"OK\"}"),
            0);
  EXPECT_EQ(text.find("box"), std::string::npos);
  EXPECT_EQ(text.find("id=\""), std::string::npos);
  // Every sample line is well-formed exposition text.
  std::istringstream lines(text);
  const std::regex sample(R"(^[a-z_]+(\{[a-z_]+="[^"]*"(,[a-z_]+="[^"]*")*\})? [-+0-9.eInf]+$)");
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    EXPECT_TRUE(std::regex_match(line, sample)) << line;
  }
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0);
}

TEST(Metrics, TakenMetricsPortIsReportedAndTheDaemonStillServes) {
  TempDir dir;
  const int metrics_port = FreeLoopbackPort();
  Daemon first(dir.path(), MetricsConfig(metrics_port));
  first.Start();
  ASSERT_TRUE(first.WaitServing()) << first.log();
  TempDir other;
  Daemon second(other.path(), MetricsConfig(metrics_port));
  second.Start();
  ASSERT_TRUE(second.WaitServing()) << second.log();
  EXPECT_NE(second.log().find("metrics: cannot listen"), std::string::npos) << second.log();
  EXPECT_NE(second.log().find("serving without the metrics endpoint"), std::string::npos);
  // The endpoint still belongs to the first daemon.
  EXPECT_EQ(Scrape(metrics_port).rfind("HTTP/1.0 200 OK", 0), 0u);
  second.Signal(SIGTERM);
  EXPECT_EQ(second.WaitExit(std::chrono::seconds(30)), 0);
}

TEST(Metrics, KinectConnectedIsZeroWhenNoDeviceOpens) {
  TempDir dir;
  const int metrics_port = FreeLoopbackPort();
  Daemon daemon(dir.path(), MetricsConfig(metrics_port));
  // The system libfreenect and no Kinect (none here, none in CI): the capture fails to open the
  // device and the gauge stays 0.
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto scraped = [&] { return ScrapeBody(metrics_port); };
  const std::string before = scraped();
  EXPECT_NE(before.find("# TYPE affordanced_kinect_connected gauge"), std::string::npos) << before;
  EXPECT_EQ(Sample(before, "affordanced_kinect_connected"), 0) << before;
  auto stub = daemon.Stub();
  v1::CaptureRequest request;
  request.mutable_kinect()->set_frames(1);
  request.mutable_kinect()->set_frame_timeout_ms(500);
  v1::CaptureResponse response;
  const grpc::Status status = stub->Capture(Deadline().get(), request, &response);
  if (status.ok()) GTEST_SKIP() << "a real Kinect is attached to this machine";
  EXPECT_EQ(Sample(scraped(), "affordanced_kinect_connected"), 0);
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0);
}

// fakenect (libfreenect's replay library) in place of libfreenect, replaying the shared
// recording from a private copy: the capture opens the "device" and the gauge reads 1.
TEST(Metrics, KinectConnectedIsOneAfterAFakenectCapture) {
  namespace fs = std::filesystem;
  const std::string recording = std::string(TEST_DATA_DIR) + "/kinect/fakenect-nyu-replay";
  if (!fs::exists(recording + "/INDEX.txt")) {
    GTEST_SKIP() << "recording " << recording << " absent";
  }
  if (!fs::exists(std::string(FAKENECT_LIB_DIR) + "/libfreenect.so.0.5")) {
    GTEST_SKIP() << "fakenect library not installed in " << FAKENECT_LIB_DIR;
  }
  TempDir dir;
  const std::string copy = dir.path() + "/recording";
  fs::create_directories(copy);
  fs::copy_file(recording + "/INDEX.txt", copy + "/INDEX.txt");
  std::ifstream index(recording + "/INDEX.txt");
  for (std::string line; std::getline(index, line);) {
    if (!line.empty()) fs::copy_file(recording + "/" + line, copy + "/" + line);
  }
  const int metrics_port = FreeLoopbackPort();
  Daemon daemon(dir.path(), MetricsConfig(metrics_port));
  daemon.set_environment(
      {{"LD_LIBRARY_PATH", FAKENECT_LIB_DIR}, {"FAKENECT_PATH", copy}, {"FAKENECT_LOOP", "0"}});
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto scraped = [&] { return ScrapeBody(metrics_port); };
  EXPECT_EQ(Sample(scraped(), "affordanced_kinect_connected"), 0);  // opened lazily
  auto stub = daemon.Stub();
  v1::CaptureRequest request;
  request.mutable_kinect()->set_frames(1);
  v1::CaptureResponse response;
  const grpc::Status status = stub->Capture(Deadline().get(), request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message() << daemon.log();
  EXPECT_EQ(response.width(), 640u);
  EXPECT_EQ(Sample(scraped(), "affordanced_kinect_connected"), 1);
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0);
}

}  // namespace
}  // namespace affordance::testing
