#include "reliability_helpers.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "config/manifest.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace affordance::testing {

using Clock = std::chrono::steady_clock;

std::unique_ptr<grpc::ClientContext> Deadline(int seconds) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return context;
}

std::vector<std::string> SampleClouds() {
  std::vector<std::string> clouds;
  auto entries = config::ReadManifestFile(SampleDir() + "/manifest.csv");
  if (!entries.ok()) return clouds;
  for (const auto& e : *entries) clouds.push_back(ReadFile(e.file));
  return clouds;
}

grpc::Status TeachBytes(v1::Affordance::Stub& stub, const std::string& bytes,
                        const std::string& label, v1::TeachResponse* response) {
  v1::TeachRequest request;
  request.mutable_cloud()->set_file(bytes);
  request.add_labels(label);
  request.set_force_store(true);
  return stub.Teach(Deadline().get(), request, response);
}

std::vector<std::int64_t> ListIds(v1::Affordance::Stub& stub, grpc::Status* status) {
  std::vector<std::int64_t> ids;
  v1::ListInstancesRequest request;
  request.set_page_size(1000);
  while (true) {
    v1::ListInstancesResponse response;
    *status = stub.ListInstances(Deadline().get(), request, &response);
    if (!status->ok()) return ids;
    for (const auto& i : response.instances()) ids.push_back(i.id());
    if (response.next_page_token().empty()) return ids;
    request.set_page_token(response.next_page_token());
  }
}

std::string FreshHealth(const std::string& address, int deadline_s) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  auto stub = grpc::health::v1::Health::NewStub(
      grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(deadline_s));
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, {}, &response);
  if (!status.ok()) return "ERROR_" + std::to_string(status.error_code());
  return grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
}

int ConnectRaw(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

int PortOf(const std::string& address) { return std::stoi(address.substr(address.rfind(':') + 1)); }

long PeakRssKb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

std::string CompressedBombPcd() {
  std::string pcd =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 5000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 5000000\nDATA binary_compressed\n";
  const std::uint32_t compressed = 1, uncompressed = 5000000u * 12u;
  pcd.append(reinterpret_cast<const char*>(&compressed), 4);
  pcd.append(reinterpret_cast<const char*>(&uncompressed), 4);
  pcd.push_back('\0');
  return pcd;
}

}  // namespace affordance::testing
