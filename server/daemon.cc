#include "server/daemon.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"
#include "server/affordance_service.h"
#include "server/auth.h"
#include "server/connection_gate.h"
#include "server/health_service.h"
#include "server/metrics.h"
#include "server/metrics_http.h"
#include "server/metrics_interceptor.h"
#include "server/notify.h"
#include "server/peer_name.h"
#include "server/tls_credentials.h"

namespace affordance::server {
namespace {

// Set by the signal thread; the main thread waits on it.
struct SignalEvents {
  std::atomic<bool> stop{false};
  int reloads = 0;  // SIGHUPs not yet handled; guarded by mutex
  std::mutex mutex;
  std::condition_variable cv;

  void Post(int signal) {
    {
      std::lock_guard lock(mutex);
      if (signal == SIGHUP) {
        ++reloads;
      } else {
        stop = true;
      }
    }
    cv.notify_all();
  }
  // Waits for a signal; true for stop, false for a reload.
  bool Wait() {
    std::unique_lock lock(mutex);
    cv.wait(lock, [this] { return stop.load() || reloads > 0; });
    if (stop) return true;
    --reloads;
    return false;
  }
};

sigset_t HandledSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  return set;
}

void StartSignalThread(SignalEvents* events) {
  std::thread([events] {
    const sigset_t set = HandledSignals();
    while (true) {
      int signal = 0;
      if (sigwait(&set, &signal) != 0) continue;
      if (signal == SIGHUP) {
        spdlog::info("received SIGHUP, re-reading the token files");
      } else {
        spdlog::info("received {}, shutting down", signal == SIGTERM ? "SIGTERM" : "SIGINT");
      }
      events->Post(signal);
      if (signal != SIGHUP) return;
    }
  }).detach();  // lives until a stop signal; the process may end first on a start-up failure
}

const char* CredentialsDirectory() { return std::getenv("CREDENTIALS_DIRECTORY"); }

void LogTokens(const Tokens& tokens) {
  spdlog::info("authorization: read {}, write {}", tokens.read ? "token" : "open",
               tokens.write ? "token" : (tokens.read ? "read token" : "open"));
}

// Watchdog probe: the gRPC server answers a health call in-process and the knowledge base can be
// read (its lock is not wedged). Any answer but a timeout counts: RESOURCE_EXHAUSTED under load
// still proves the server is alive.
// With the daemon's own listener the call goes through a new connection to it, so a listener that
// stopped accepting fails the check (and systemd restarts the daemon) while in-process calls
// would still pass.
bool SelfCheck(const std::shared_ptr<grpc::Channel>& in_process, const ConnectionGate* gate,
               const AffordanceService& service) {
  std::shared_ptr<grpc::Channel> channel = in_process;
  if (gate != nullptr) {
    if (std::chrono::steady_clock::now() - gate->last_loop() > std::chrono::seconds(5)) {
      return false;
    }
    grpc::ChannelArguments args;
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);  // a connection of its own
    channel =
        grpc::CreateCustomChannel(gate->local_address(), grpc::InsecureChannelCredentials(), args);
  }
  auto stub = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, {}, &response);
  if (status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) return false;
  (void)service.size();  // blocks if the knowledge base lock is wedged
  return true;
}

}  // namespace

int EffectiveServerThreads(const DaemonConfig& config) {
  return std::max(config.server_threads, config.limits.max_concurrent_requests + 16);
}

int RaiseDescriptorLimit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) == 0 && limit.rlim_cur < limit.rlim_max) {
    limit.rlim_cur = std::min<rlim_t>(limit.rlim_max, 1 << 20);
    setrlimit(RLIMIT_NOFILE, &limit);
  }
  return DescriptorLimit();
}

void BlockTerminationSignals() {
  const sigset_t set = HandledSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int RunDaemon(const DaemonConfig& config) {
  static SignalEvents events;  // outlives the detached signal thread
  StartSignalThread(&events);
  const int descriptor_limit = RaiseDescriptorLimit();
  if (descriptor_limit < 256) {
    spdlog::warn("descriptor limit {} is low: few client connections fit", descriptor_limit);
  }
  NotifySystemd("STATUS=starting");

  auto tokens = LoadTokens(config.security, CredentialsDirectory());
  if (!tokens.ok()) {
    spdlog::critical("cannot load tokens: {}", tokens.status().message());
    return 1;
  }
  LogTokens(*tokens);
  auto credentials = MakeServerCredentials(config.security);
  if (!credentials.ok()) {
    spdlog::critical("cannot set up TLS: {}", credentials.status().message());
    return 1;
  }
  CallGuard guard(std::move(tokens).value(), config.limits.max_concurrent_per_peer);

  // Start-up timing (issue 5): opening (quick_check) and loading are logged separately.
  const auto open_start = std::chrono::steady_clock::now();
  storage::StoreOptions store_options;
  store_options.exclusive = true;  // one daemon per store
  auto store = storage::KnowledgeStore::Open(config.store_path, store_options);
  const auto open_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - open_start)
          .count();
  if (!store.ok()) {
    spdlog::critical("cannot open knowledge store {}: {}", config.store_path,
                     store.status().ToString());
    return 1;
  }
  AffordanceService service(config, std::move(store).value());
  service.set_call_guard(&guard);
  Metrics metrics;
  auto heartbeat = std::make_shared<Heartbeat>();

  // Our own grpc.health.v1 (gRPC's default would answer SERVING before the knowledge base is
  // loaded): NOT_SERVING until SetServing(true) below.
  HealthService health({v1::Affordance::service_full_name()});
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int selected_port = 0;
  // Plaintext: the daemon's own listener (server/connection_gate.h) survives descriptor
  // exhaustion. TLS needs gRPC's listener (connections handed over by descriptor are plaintext
  // only); it runs with the descriptor limit raised (RaiseDescriptorLimit).
  std::unique_ptr<ConnectionGate> gate;
  if (config.security.tls_cert_file.empty()) {
    ConnectionGateOptions gate_options;
    gate_options.max_connections = config.limits.max_connections;
    gate_options.silent_timeout =
        std::chrono::milliseconds(config.limits.connection_silent_timeout_ms);
    auto listening = ConnectionGate::Listen(config.listen, gate_options);
    if (!listening.ok()) {
      spdlog::critical("{} (address in use or invalid)", listening.status().message());
      return 1;
    }
    gate = std::move(listening).value();
    selected_port = gate->port();
    SetPeerResolver([g = gate.get()](std::string_view peer) { return g->ResolvePeer(peer); });
  } else {
    builder.AddListeningPort(config.listen, *credentials, &selected_port);
  }
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_IDLE_MS, config.limits.connection_idle_ms);
  // A little above the cloud limit, so that an oversize upload reaches the handler and gets a
  // clear RESOURCE_EXHAUSTED; far larger messages are refused by gRPC (also RESOURCE_EXHAUSTED).
  const std::size_t receive_limit = config.limits.max_cloud_bytes + (1u << 20);
  builder.SetMaxReceiveMessageSize(
      static_cast<int>(std::min<std::size_t>(receive_limit, INT32_MAX)));
  // gRPC refuses calls itself ("Server Threadpool Exhausted") once its threads are taken, health
  // included. The thread cap stays above the daemon's own admission limit so that overload is
  // answered by the daemon (RESOURCE_EXHAUSTED with a retry hint) and health and status always
  // find a thread.
  const int threads = EffectiveServerThreads(config);
  grpc::ResourceQuota quota("affordanced");
  quota.SetMaxThreads(threads);
  builder.SetResourceQuota(quota);
  builder.RegisterService(&service);
  builder.RegisterService(&health);
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::make_unique<MetricsInterceptorFactory>(&metrics, heartbeat));
  builder.experimental().SetInterceptorCreators(std::move(interceptors));
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || selected_port == 0) {
    spdlog::critical("cannot listen on {} (address in use or invalid)", config.listen);
    return 1;
  }
  if (gate) gate->Start(server.get());
  spdlog::info("affordanced listening on {} (port {}, {}), store {}; {} server threads, {}",
               config.listen, selected_port,
               config.security.tls_cert_file.empty() ? "plaintext" : "TLS", config.store_path,
               threads,
               gate ? "at most " + std::to_string(gate->stats().max_connections) + " connections"
                    : "descriptor limit " + std::to_string(DescriptorLimit()));

  std::atomic<bool> serving{false};
  metrics.AddGauge("affordanced_knowledge_base_instances", "Instances in the knowledge base.",
                   [&service] { return static_cast<double>(service.size()); });
  const ConnectionGate* gate_view = gate.get();
  const auto listener_alive = [gate_view] {
    return gate_view == nullptr ||
           std::chrono::steady_clock::now() - gate_view->last_loop() < std::chrono::seconds(5);
  };
  metrics.AddGauge("affordanced_serving",
                   "1 while the daemon serves (health SERVING and the listener accepting).",
                   [&serving, listener_alive] { return serving && listener_alive() ? 1.0 : 0.0; });
  if (gate) {
    metrics.AddGauge("affordanced_connections_open", "Client connections open.",
                     [gate_view] { return static_cast<double>(gate_view->stats().open); });
    metrics.AddGauge("affordanced_connections_max", "The connection cap.", [gate_view] {
      return static_cast<double>(gate_view->stats().max_connections);
    });
    metrics.AddGauge("affordanced_connections_shed_total",
                     "Connections closed at once because every slot was busy.",
                     [gate_view] { return static_cast<double>(gate_view->stats().shed); });
    metrics.AddGauge("affordanced_connections_evicted_total",
                     "Idle or silent connections shut down to make room.",
                     [gate_view] { return static_cast<double>(gate_view->stats().evicted); });
    metrics.AddGauge("affordanced_accept_errors_total",
                     "accept4 failures (descriptor exhaustion) the listener recovered from.",
                     [gate_view] { return static_cast<double>(gate_view->stats().accept_errors); });
  }
  std::unique_ptr<MetricsHttpServer> metrics_http;
  if (!config.metrics.listen.empty()) {
    auto started =
        MetricsHttpServer::Start(config.metrics.listen, [&metrics] { return metrics.Render(); });
    if (!started.ok()) {
      // Observability must not take the robot's service down (nor trap Restart= in a loop on a
      // port conflict): serve without the endpoint and say so loudly.
      spdlog::error("{}; serving without the metrics endpoint", started.status().message());
    } else {
      metrics_http = std::move(started).value();
      spdlog::info("metrics on http://{}/metrics (port {})", config.metrics.listen,
                   metrics_http->port());
    }
  }

  NotifySystemd("STATUS=loading the knowledge base");
  const auto load_start = std::chrono::steady_clock::now();
  core::Status ready = service.Load();
  if (ready.ok()) {
    spdlog::info(
        "loaded {} instances in {:.0f} ms (store opened and checked in {:.0f} ms)", service.size(),
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - load_start)
            .count(),
        open_ms);
    if (service.size() == 0 && !config.seed_manifest.empty()) {
      NotifySystemd("STATUS=seeding from " + config.seed_manifest);
    }
    ready = service.SeedIfEmpty(config.seed_manifest, events.stop);
  }
  if (!ready.ok() && !events.stop) {
    spdlog::critical("start-up failed: {}", ready.ToString());
    metrics_http.reset();
    health.Stop();
    if (gate) gate->Stop();
    server->Shutdown(std::chrono::system_clock::now());
    service.Close();
    return 1;
  }
  std::unique_ptr<Watchdog> watchdog;
  if (!events.stop) {
    service.SetServing();
    health.SetServing(true);
    serving = true;
    spdlog::info("SERVING with {} instances ({} / {})", service.size(),
                 core::LearnerKindName(config.learner.learner),
                 core::SimilarityKindName(config.learner.similarity));
    NotifySystemd("READY=1\nSTATUS=serving " + std::to_string(service.size()) + " instances");
    const auto interval = SystemdWatchdogInterval();
    if (interval.count() > 0) {
      spdlog::info("systemd watchdog every {} ms", interval.count() / 1000);
      auto channel = server->InProcessChannel(grpc::ChannelArguments());
      watchdog = std::make_unique<Watchdog>(
          interval, heartbeat,
          [channel, gate_view, &service] { return SelfCheck(channel, gate_view, service); },
          [](const std::string& state) { NotifySystemd(state); });
    }
  }

  while (!events.Wait()) {  // SIGHUP: rotate tokens without a restart
    NotifySystemd("RELOADING=1");
    auto reloaded = LoadTokens(config.security, CredentialsDirectory());
    if (reloaded.ok()) {
      LogTokens(*reloaded);
      guard.ReplaceTokens(std::move(reloaded).value());
    } else {
      spdlog::error("token reload failed, keeping the previous tokens: {}",
                    reloaded.status().message());
    }
    NotifySystemd("READY=1");
  }
  NotifySystemd("STOPPING=1\nSTATUS=shutting down");
  serving = false;
  health.Stop();
  service.BeginShutdown();
  // In-flight calls get the grace period to finish (their similarity loops see the shutdown
  // and stop early). gRPC's own Shutdown(deadline) would also wait that long for idle client
  // connections to go away, so wait for our calls here and then shut down promptly.
  const bool idle = service.WaitIdle(std::chrono::steady_clock::now() +
                                     std::chrono::seconds(config.limits.shutdown_grace_s));
  if (!idle) spdlog::warn("grace period over; cancelling the calls still running");
  watchdog.reset();
  if (gate) gate->Stop();
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::milliseconds(200));
  metrics_http.reset();
  service.Close();
  spdlog::info("stopped");
  return 0;
}

}  // namespace affordance::server
