#include "server/daemon.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <set>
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
#include "storage/postgres_locator.h"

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
               const engine::KnowledgeEngine& engine) {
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
  (void)engine.size();  // blocks if the knowledge base lock is wedged
  return true;
}

// The daemon's life, one step a method: Start (tokens, TLS, store, engine, gRPC server, metrics),
// Load (the knowledge base, seeding an empty one), Serve (SERVING, watchdog, SIGHUP reloads until a
// stop signal), Shutdown (NOT_SERVING, the grace period, server and store closed). Members are
// declared in the order they must be destroyed in reverse.
class Daemon {
 public:
  Daemon(const DaemonConfig& config, SignalEvents* events) : config_(config), events_(events) {}

  // 1 when start-up fails, 0 after a clean shutdown.
  int Run() {
    if (!Start()) return 1;
    if (!Load()) {
      Abort();
      return 1;
    }
    if (!events_->stop) Serve();
    Shutdown();
    return 0;
  }

 private:
  bool Start() {
    const int descriptor_limit = RaiseDescriptorLimit();
    if (descriptor_limit < 256) {
      spdlog::warn("descriptor limit {} is low: few client connections fit", descriptor_limit);
    }
    NotifySystemd("STATUS=starting");
    auto tokens = LoadTokens(config_.security, CredentialsDirectory());
    if (!tokens.ok()) {
      spdlog::critical("cannot load tokens: {}", tokens.status().message());
      return false;
    }
    LogTokens(*tokens);
    auto credentials = MakeServerCredentials(config_.security);
    if (!credentials.ok()) {
      spdlog::critical("cannot set up TLS: {}", credentials.status().message());
      return false;
    }
    guard_ = std::make_unique<CallGuard>(std::move(tokens).value(),
                                         config_.limits.max_concurrent_per_peer);
    if (!OpenStore()) return false;
    service_ = std::make_unique<AffordanceService>(config_, engine_.get());
    service_->set_call_guard(guard_.get());
    return StartServer(*credentials);
  }

  // Opening and loading are timed and logged separately; SQLite's quick_check runs beside the
  // load (StoreOptions::check_while_loading), so its time is part of the load's.
  bool OpenStore() {
    const auto open_start = std::chrono::steady_clock::now();
    storage::StoreOptions store_options;
    store_options.exclusive = true;            // one daemon per store
    store_options.check_while_loading = true;  // quick_check on a second core while loading
    store_options.statement_timeout_ms = config_.postgresql.statement_timeout_ms;
    store_options.max_connections = config_.postgresql.max_connections;
    store_options.connect_timeout_s = config_.postgresql.connect_timeout_s;
    auto store = storage::KnowledgeStore::Open(config_.store_path, store_options);
    open_ms_ = MsSince(open_start);
    if (!store.ok()) {
      spdlog::critical("cannot open knowledge store {}: {}",
                       storage::RedactLocator(config_.store_path), store.status().ToString());
      return false;
    }
    engine_ = std::make_unique<engine::KnowledgeEngine>(config_, std::move(store).value());
    return true;
  }

  bool StartServer(const std::shared_ptr<grpc::ServerCredentials>& credentials) {
    // Our own grpc.health.v1 (gRPC's default would answer SERVING before the knowledge base is
    // loaded): NOT_SERVING until Serve.
    health_ =
        std::make_unique<HealthService>(std::set<std::string>{v1::Affordance::service_full_name()});
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
    grpc::ServerBuilder builder;
    int selected_port = 0;
    // Plaintext: the daemon's own listener (server/connection_gate.h) survives descriptor
    // exhaustion. TLS needs gRPC's listener (connections handed over by descriptor are plaintext
    // only); it runs with the descriptor limit raised (RaiseDescriptorLimit).
    if (config_.security.tls_cert_file.empty()) {
      ConnectionGateOptions gate_options;
      gate_options.max_connections = config_.limits.max_connections;
      gate_options.silent_timeout =
          std::chrono::milliseconds(config_.limits.connection_silent_timeout_ms);
      auto listening = ConnectionGate::Listen(config_.listen, gate_options);
      if (!listening.ok()) {
        spdlog::critical("{} (address in use or invalid)", listening.status().message());
        return false;
      }
      gate_ = std::move(listening).value();
      selected_port = gate_->port();
      SetPeerResolver([g = gate_.get()](std::string_view peer) { return g->ResolvePeer(peer); });
    } else {
      builder.AddListeningPort(config_.listen, credentials, &selected_port);
    }
    builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_IDLE_MS, config_.limits.connection_idle_ms);
    // A little above the cloud limit, so that an oversize upload reaches the handler and gets a
    // clear RESOURCE_EXHAUSTED; far larger messages are refused by gRPC (also RESOURCE_EXHAUSTED).
    const std::size_t receive_limit = config_.limits.max_cloud_bytes + (1u << 20);
    builder.SetMaxReceiveMessageSize(
        static_cast<int>(std::min<std::size_t>(receive_limit, INT32_MAX)));
    // gRPC refuses calls itself ("Server Threadpool Exhausted") once its threads are taken,
    // health included. The thread cap stays above the daemon's own admission limit so that
    // overload is answered by the daemon (RESOURCE_EXHAUSTED with a retry hint) and health and
    // status always find a thread.
    const int threads = EffectiveServerThreads(config_);
    grpc::ResourceQuota quota("affordanced");
    quota.SetMaxThreads(threads);
    builder.SetResourceQuota(quota);
    builder.RegisterService(service_.get());
    builder.RegisterService(health_.get());
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>>
        interceptors;
    interceptors.push_back(std::make_unique<MetricsInterceptorFactory>(&metrics_, heartbeat_));
    builder.experimental().SetInterceptorCreators(std::move(interceptors));
    server_ = builder.BuildAndStart();
    if (!server_ || selected_port == 0) {
      spdlog::critical("cannot listen on {} (address in use or invalid)", config_.listen);
      return false;
    }
    if (gate_) gate_->Start(server_.get());
    spdlog::info(
        "affordanced listening on {} (port {}, {}), store {}; {} server threads, {}",
        config_.listen, selected_port, config_.security.tls_cert_file.empty() ? "plaintext" : "TLS",
        storage::RedactLocator(config_.store_path), threads,
        gate_ ? "at most " + std::to_string(gate_->stats().max_connections) + " connections"
              : "descriptor limit " + std::to_string(DescriptorLimit()));
    AddGauges();
    StartMetricsEndpoint();
    return true;
  }

  void AddGauges() {
    const engine::KnowledgeEngine* engine = engine_.get();
    metrics_.AddGauge("affordanced_knowledge_base_instances", "Instances in the knowledge base.",
                      [engine] { return static_cast<double>(engine->size()); });
    metrics_.AddGauge("affordanced_store_degraded",
                      "1 while the knowledge base store cannot be reached (writes UNAVAILABLE).",
                      [engine] { return engine->StoreHealth().ok() ? 0.0 : 1.0; });
    const ConnectionGate* gate = gate_.get();
    const auto listener_alive = [gate] {
      return gate == nullptr ||
             std::chrono::steady_clock::now() - gate->last_loop() < std::chrono::seconds(5);
    };
    metrics_.AddGauge("affordanced_serving",
                      "1 while the daemon serves (health SERVING and the listener accepting).",
                      [this, listener_alive] { return serving_ && listener_alive() ? 1.0 : 0.0; });
    if (gate == nullptr) return;
    using Read = double (*)(const ConnectionGateStats&);
    const struct {
      const char* name;
      const char* help;
      Read read;
    } gauges[] = {
        {"affordanced_connections_open", "Client connections open.",
         [](const ConnectionGateStats& s) { return static_cast<double>(s.open); }},
        {"affordanced_connections_max", "The connection cap.",
         [](const ConnectionGateStats& s) { return static_cast<double>(s.max_connections); }},
        {"affordanced_connections_shed_total",
         "Connections closed at once because every slot was busy.",
         [](const ConnectionGateStats& s) { return static_cast<double>(s.shed); }},
        {"affordanced_connections_evicted_total",
         "Idle or silent connections shut down to make room.",
         [](const ConnectionGateStats& s) { return static_cast<double>(s.evicted); }},
        {"affordanced_connections_expired_total",
         "Connections closed unheard after the silent timeout.",
         [](const ConnectionGateStats& s) { return static_cast<double>(s.expired); }},
        {"affordanced_accept_errors_total",
         "accept4 failures (descriptor exhaustion) the listener recovered from.",
         [](const ConnectionGateStats& s) { return static_cast<double>(s.accept_errors); }},
    };
    for (const auto& g : gauges) {
      metrics_.AddGauge(g.name, g.help, [gate, read = g.read] { return read(gate->stats()); });
    }
  }

  void StartMetricsEndpoint() {
    if (config_.metrics.listen.empty()) return;
    auto started =
        MetricsHttpServer::Start(config_.metrics.listen, [this] { return metrics_.Render(); });
    if (!started.ok()) {
      // Observability must not take the robot's service down (nor trap Restart= in a loop on a
      // port conflict): serve without the endpoint and say so loudly.
      spdlog::error("{}; serving without the metrics endpoint", started.status().message());
      return;
    }
    metrics_http_ = std::move(started).value();
    spdlog::info("metrics on http://{}/metrics (port {})", config_.metrics.listen,
                 metrics_http_->port());
  }

  bool Load() {
    NotifySystemd("STATUS=loading the knowledge base");
    const auto load_start = std::chrono::steady_clock::now();
    core::Status ready = engine_->Load();
    if (ready.ok()) {
      spdlog::info("loaded {} instances in {:.0f} ms (store opened and checked in {:.0f} ms)",
                   engine_->size(), MsSince(load_start), open_ms_);
      if (engine_->size() == 0 && !config_.seed_manifest.empty()) {
        NotifySystemd("STATUS=seeding from " + config_.seed_manifest);
      }
      ready = engine_->SeedIfEmpty(config_.seed_manifest, events_->stop);
    }
    // A shared base (PostgreSQL): other daemons commit to it too.
    if (ready.ok() && storage::IsPostgresLocator(config_.store_path)) {
      engine_->StartFollowing();
      spdlog::info(
          "following the shared knowledge base: commits of other daemons are applied as they land");
    }
    if (ready.ok() || events_->stop) return true;
    spdlog::critical("start-up failed: {}", ready.ToString());
    return false;
  }

  // A start-up failure after the server started: everything down at once.
  void Abort() {
    metrics_http_.reset();
    health_->Stop();
    if (gate_) gate_->Stop();
    server_->Shutdown(std::chrono::system_clock::now());
    engine_->Close();
  }

  void Serve() {
    engine_->SetServing();
    health_->SetServing(true);
    serving_ = true;
    spdlog::info("SERVING with {} instances ({} / {})", engine_->size(),
                 core::LearnerKindName(config_.learner.learner),
                 core::SimilarityKindName(config_.learner.similarity));
    NotifySystemd("READY=1\nSTATUS=serving " + std::to_string(engine_->size()) + " instances");
    const auto interval = SystemdWatchdogInterval();
    if (interval.count() > 0) {
      spdlog::info("systemd watchdog every {} ms", interval.count() / 1000);
      auto channel = server_->InProcessChannel(grpc::ChannelArguments());
      watchdog_ = std::make_unique<Watchdog>(
          interval, heartbeat_,
          [channel, gate = gate_.get(), engine = engine_.get()] {
            return SelfCheck(channel, gate, *engine);
          },
          [](const std::string& state) { NotifySystemd(state); });
    }
    while (!events_->Wait()) {  // SIGHUP: rotate tokens without a restart
      NotifySystemd("RELOADING=1");
      auto reloaded = LoadTokens(config_.security, CredentialsDirectory());
      if (reloaded.ok()) {
        LogTokens(*reloaded);
        guard_->ReplaceTokens(std::move(reloaded).value());
      } else {
        spdlog::error("token reload failed, keeping the previous tokens: {}",
                      reloaded.status().message());
      }
      NotifySystemd("READY=1");
    }
  }

  void Shutdown() {
    NotifySystemd("STOPPING=1\nSTATUS=shutting down");
    serving_ = false;
    health_->Stop();
    engine_->BeginShutdown();
    // In-flight calls get the grace period to finish (their similarity loops see the shutdown
    // and stop early). gRPC's own Shutdown(deadline) would also wait that long for idle client
    // connections to go away, so wait for our calls here and then shut down promptly.
    const bool idle = service_->WaitIdle(std::chrono::steady_clock::now() +
                                         std::chrono::seconds(config_.limits.shutdown_grace_s));
    if (!idle) spdlog::warn("grace period over; cancelling the calls still running");
    watchdog_.reset();
    if (gate_) gate_->Stop();
    server_->Shutdown(std::chrono::system_clock::now() + std::chrono::milliseconds(200));
    metrics_http_.reset();
    engine_->Close();
    spdlog::info("stopped");
  }

  static double MsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
  }

  const DaemonConfig& config_;
  SignalEvents* const events_;
  double open_ms_ = 0;
  std::atomic<bool> serving_{false};
  std::unique_ptr<CallGuard> guard_;
  std::unique_ptr<engine::KnowledgeEngine> engine_;
  std::unique_ptr<AffordanceService> service_;
  Metrics metrics_;
  std::shared_ptr<Heartbeat> heartbeat_ = std::make_shared<Heartbeat>();
  std::unique_ptr<HealthService> health_;
  std::unique_ptr<ConnectionGate> gate_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<MetricsHttpServer> metrics_http_;
  std::unique_ptr<Watchdog> watchdog_;
};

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
  Daemon daemon(config, &events);
  return daemon.Run();
}

}  // namespace affordance::server
