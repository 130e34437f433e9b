#include "server/daemon.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "server/affordance_service.h"

namespace affordance::server {
namespace {

// Set by the signal thread; the main thread waits on it.
struct StopSignal {
  std::atomic<bool> requested{false};
  std::mutex mutex;
  std::condition_variable cv;

  void Request() {
    {
      std::lock_guard lock(mutex);
      requested = true;
    }
    cv.notify_all();
  }
  void Wait() {
    std::unique_lock lock(mutex);
    cv.wait(lock, [this] { return requested.load(); });
  }
};

void StartSignalThread(StopSignal* stop) {
  std::thread([stop] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGINT);
    int signal = 0;
    if (sigwait(&set, &signal) == 0) {
      spdlog::info("received {}, shutting down", signal == SIGTERM ? "SIGTERM" : "SIGINT");
    }
    stop->Request();
  }).detach();  // lives until a signal; the process may end first on a start-up failure
}

}  // namespace

void BlockTerminationSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int RunDaemon(const DaemonConfig& config) {
  static StopSignal stop;  // outlives the detached signal thread
  StartSignalThread(&stop);

  auto store = storage::KnowledgeStore::Open(config.store_path);
  if (!store.ok()) {
    spdlog::critical("cannot open knowledge store {}: {}", config.store_path,
                     store.status().ToString());
    return 1;
  }
  AffordanceService service(config, std::move(store).value());

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int selected_port = 0;
  builder.AddListeningPort(config.listen, grpc::InsecureServerCredentials(), &selected_port);
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  // A little above the cloud limit, so that an oversize upload reaches the handler and gets a
  // clear RESOURCE_EXHAUSTED; far larger messages are refused by gRPC (also RESOURCE_EXHAUSTED).
  const std::size_t receive_limit = config.limits.max_cloud_bytes + (1u << 20);
  builder.SetMaxReceiveMessageSize(
      static_cast<int>(std::min<std::size_t>(receive_limit, INT32_MAX)));
  grpc::ResourceQuota quota("affordanced");
  quota.SetMaxThreads(config.server_threads);
  builder.SetResourceQuota(quota);
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || selected_port == 0) {
    spdlog::critical("cannot listen on {} (address in use or invalid)", config.listen);
    return 1;
  }
  grpc::HealthCheckServiceInterface* health = server->GetHealthCheckService();
  health->SetServingStatus(false);
  spdlog::info("affordanced listening on {} (port {}), store {}", config.listen, selected_port,
               config.store_path);

  core::Status ready = service.Load();
  if (ready.ok()) {
    spdlog::info("loaded {} instances", service.size());
    ready = service.SeedIfEmpty(config.seed_manifest, stop.requested);
  }
  if (!ready.ok() && !stop.requested) {
    spdlog::critical("start-up failed: {}", ready.ToString());
    server->Shutdown(std::chrono::system_clock::now());
    service.Close();
    return 1;
  }
  if (!stop.requested) {
    service.SetServing();
    health->SetServingStatus(true);
    spdlog::info("SERVING with {} instances ({} / {})", service.size(),
                 core::LearnerKindName(config.learner.learner),
                 core::SimilarityKindName(config.learner.similarity));
  }

  stop.Wait();
  health->SetServingStatus(false);
  service.BeginShutdown();
  // In-flight calls get the grace period to finish (their similarity loops see the shutdown
  // and stop early). gRPC's own Shutdown(deadline) would also wait that long for idle client
  // connections to go away, so wait for our calls here and then shut down promptly.
  const bool idle = service.WaitIdle(std::chrono::steady_clock::now() +
                                     std::chrono::seconds(config.limits.shutdown_grace_s));
  if (!idle) spdlog::warn("grace period over; cancelling the calls still running");
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::milliseconds(200));
  service.Close();
  spdlog::info("stopped");
  return 0;
}

}  // namespace affordance::server
